#!/usr/bin/env python3
"""docs/figures/crossval_directions.png from docs/validation/crossval.json:
each held-out run's speed error (grey box and black box) and its own floor
against its direction, one panel per speed (needs gnuplot). Usage:
figure.py RESULTS_DIR OUTPUT.png"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tables import floor_of  # noqa: E402


def main():
    d, png = sys.argv[1], sys.argv[2]
    with open(os.path.join(d, 'crossval.json')) as f:
        cv = json.load(f)
    runs = [r for fold in cv['folds'] for r in fold['runs']]
    dat = os.path.join(d, 'crossval_directions.dat')
    with open(dat, 'w') as f:
        for speed in (0.1, 0.2, 0.3):
            for group in ('gray', 'green'):
                rs = sorted((r for r in runs if r['group'] == group
                             and abs(r['speed'] - speed) < 1e-6),
                            key=lambda r: r['direction_deg'])
                f.write('# %s %.1f\n' % (group, speed))
                for r in rs:
                    f.write('%g %g %g %g\n' % (
                        r['direction_deg'], 100 * r['speed_pooled'],
                        100 * r['black_box_speed_pooled'],
                        100 * floor_of(r['file'])))
                f.write('\n\n')
    script = """
set terminal pngcairo size 960,900 noenhanced font 'DejaVu Sans,11'
set output '%s'
set grid
set key outside right top
set xrange [0:360]
set xtics 30
set multiplot layout 3,1 title 'Held-out runs of kiwi crossval (5 folds of directions)'
""" % png
    for k, speed in enumerate((0.1, 0.2, 0.3)):
        gray, green = 2 * k, 2 * k + 1
        script += """
set ylabel '%.1f m/s: error (%%)'
set yrange [0:%d]
plot '%s' index %d using 1:2 with points pt 7 ps 0.6 lc rgb '#555555' title 'grey box, gray', \\
  '' index %d using 1:2 with points pt 7 ps 0.6 lc rgb '#009e73' title 'grey box, green', \\
  '' index %d using 1:3 with points pt 1 ps 0.6 lc rgb '#e69f00' title 'black box, gray', \\
  '' index %d using 1:4 with lines lw 1 lc rgb '#56b4e9' title 'floor, gray'
""" % (speed, 40 if k == 0 else 20, dat, gray, green, gray, gray)
    script += "unset multiplot\n"
    subprocess.run(['gnuplot'], input=script.encode(), check=True)


if __name__ == '__main__':
    main()
