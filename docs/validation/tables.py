#!/usr/bin/env python3
"""The tables of docs/validation.md from the results docs/validation/make.sh
writes (the Python standard library only). Usage: tables.py RESULTS_DIR

The measurement's floor of a run is computed here from the run itself: the
scatter of each motor's logged speed about its own mean after the first
0.5 s, the quantisation (2.83 rad/s / sqrt(12)) taken out, pooled over the
motors, relative to the RMS of the logged speeds over the whole run (the
normalisation of kiwi validate's speed_pooled). No model driven by the
set-points can go below it.
"""
import glob
import json
import math
import os
import statistics
import sys

QUANTUM = 2.8274333882308138


def read_run(path):
    """The columns of a Robotino 2 log: {name: [values]}."""
    with open(path) as f:
        lines = f.read().splitlines()
    names = lines[2].rstrip(';').split(';')
    cols = {n: [] for n in names}
    for line in lines[3:]:
        for n, v in zip(names, line.rstrip(';').split(';')):
            cols[n].append(float(v))
    return cols


def floor_of(path, channel='vel', quantum=QUANTUM):
    """The run's floor for its speeds ('vel') or currents ('cur', quantum
    1/39 A)."""
    r = read_run(path)
    t = [v / 1000.0 for v in r['t']]
    total = scatter = 0.0
    rows = late = 0
    for j in (1, 2, 3):
        w = r['m%d%s' % (j, channel)]
        total += sum(v * v for v in w)
        rows += len(w)
        tail = [v for v, ti in zip(w, t) if ti > 0.5]
        mean = sum(tail) / len(tail)
        scatter += sum((v - mean) ** 2 for v in tail)
        late += len(tail)
    s2 = max(scatter / late - quantum ** 2 / 12.0, 0.0)
    return math.sqrt(s2) / math.sqrt(total / rows)


def pct(x):
    return '%.2f %%' % (100.0 * x) if x is not None else '-'


def load(path):
    with open(path) as f:
        return json.load(f)


def crossval_table(d):
    cv = load(os.path.join(d, 'crossval.json'))
    runs = [r for fold in cv['folds'] for r in fold['runs']]
    groups = {}
    for r in runs:
        key = (r['group'], round(r['speed'], 2))
        groups.setdefault(key, []).append(r)
    print('| surface | m/s | runs | grey box: median | largest | current median'
          ' | black box median | grey better on | floor median | grey / floor'
          ' | current floor |')
    print('|---|---|---|---|---|---|---|---|---|---|---|')
    summary = []
    for (g, s), rs in sorted(groups.items()):
        grey = [r['speed_pooled'] for r in rs]
        cur = [r['current_pooled'] for r in rs]
        black = [r['black_box_speed_pooled'] for r in rs]
        floors = [floor_of(r['file']) for r in rs]
        cfloors = [floor_of(r['file'], 'cur', 1.0 / 39.0) for r in rs]
        better = sum(a < b for a, b in zip(grey, black))
        ratio = statistics.median(grey) / statistics.median(floors)
        print('| %s | %.1f | %d | %s | %s | %.1f %% | %s | %d of %d | %s | %.2f'
              ' | %.1f %% |'
              % (g, s, len(rs), pct(statistics.median(grey)), pct(max(grey)),
                 100 * statistics.median(cur), pct(statistics.median(black)),
                 better, len(rs), pct(statistics.median(floors)), ratio,
                 100 * statistics.median(cfloors)))
        summary.append((g, s, grey, black))
    allg = [x for _, _, g, _ in summary for x in g]
    allb = [x for _, _, _, b in summary for x in b]
    better = sum(a < b for a, b in zip(allg, allb))
    print()
    print('All %d held-out runs: grey box better than the black box on %d '
          '(%.1f %%); %d above 15 %%, the largest %.2f %%.'
          % (len(allg), better, 100.0 * better / len(allg),
             sum(x > 0.15 for x in allg), 100 * max(allg)))
    print()
    print('Each fold\'s fitted values (the spread says how well the data pin '
          'them down):')
    print()
    names = list(cv['folds'][0]['params'].keys())
    print('| fold | train | test | ' + ' | '.join(names) + ' |')
    print('|---' * (len(names) + 3) + '|')
    for fold in cv['folds']:
        print('| %d | %d | %d | ' % (fold['fold'], fold['train'], fold['test'])
              + ' | '.join('%.4g' % fold['params'][n] for n in names) + ' |')


def fit_table(d):
    fit = load(os.path.join(d, 'fit.json'))
    print('| parameter | fitted | standard error |')
    print('|---|---|---|')
    for name, p in fit['params'].items():
        flag = '' if p['identifiable'] else ' (not identifiable)'
        print('| `%s` | %.5g | %.2g%s |' % (name, p['value'], p['stderr'], flag))
    print()
    print('Cost %.5g from %.5g; %d iterations, %d simulations.'
          % (fit['cost'], fit['start_cost'], fit['iterations'],
             fit['evaluations']))
    for s in ('gray', 'green'):
        path = os.path.join(d, 'slip_%s.json' % s)
        if os.path.exists(path):
            slip = load(path)
            print()
            print('Slip on %s: ' % s + ', '.join(
                '%s %.3f +- %.3f' % (n, p['value'], p['stderr'])
                for n, p in slip['params'].items()))


def pooled_rows(v):
    return {(p['group'], round(p['speed'], 2)): p for p in v['pooled']}


def fewshot_table(d):
    for src, dst in (('gray', 'green'), ('green', 'gray')):
        base = os.path.join(d, 'unchanged_%s_on_%s.json' % (src, dst))
        if not os.path.exists(base):
            continue
        unchanged = pooled_rows(load(base))
        own = pooled_rows(load(os.path.join(d, 'validate_%s.json' % dst)))
        shots = sorted(glob.glob(os.path.join(
            d, 'oneshot_%s_to_%s_*.json' % (src, dst))))
        print()
        print('From the %s-only fit to %s (%d single runs tried):'
              % (src, dst, len(shots)))
        print()
        print('| m/s | %s file unchanged | one %s run: median of the medians |'
              ' best / worst single run | all %s runs fitted (in sample) |'
              % (src, dst, dst))
        print('|---|---|---|---|---|')
        per = [pooled_rows(load(s)) for s in shots]
        for key in sorted(unchanged):
            meds = [p[key]['speed_median'] for p in per if key in p]
            print('| %.1f | %s | %s | %s / %s | %s |'
                  % (key[1], pct(unchanged[key]['speed_median']),
                     pct(statistics.median(meds)), pct(min(meds)),
                     pct(max(meds)), pct(own[key]['speed_median'])))


def pose_table(d):
    print('| surface | m/s | runs | end point: median | largest | RMS along'
          ' the run: median |')
    print('|---|---|---|---|---|---|')
    for s in ('gray', 'green'):
        v = load(os.path.join(d, 'validate_%s.json' % s))
        groups = {}
        for r in v['runs']:
            if r.get('pose_final_mm') is None:
                continue
            groups.setdefault(round(r['speed'], 2), []).append(r)
        for speed, rs in sorted(groups.items()):
            fin = [r['pose_final_mm'] for r in rs]
            rms = [r['pose_rms_mm'] for r in rs]
            print('| %s | %.1f | %d | %.0f mm | %.0f mm | %.0f mm |'
                  % (s, speed, len(rs), statistics.median(fin), max(fin),
                     statistics.median(rms)))


def timing_table(d):
    t = load(os.path.join(d, 'timing.json'))
    h = t['rows_histogram']
    print('%d set-point changes; rows until the speed answers: ' % t['changes']
          + ', '.join('%d rows: %d' % (k + 1, n) for k, n in enumerate(h) if n)
          + '; a constant dead time of %.3f s explains %.1f %%.'
          % (t['delay'], 100 * t['explained']))


def main():
    d = sys.argv[1] if len(sys.argv) > 1 else 'docs/validation'
    for title, fn in (('Timing', timing_table),
                      ('Cross-validation (runs never fitted on)', crossval_table),
                      ('The shipped fit', fit_table),
                      ('A new floor from one run', fewshot_table),
                      ('Pose', pose_table)):
        print('### ' + title)
        print()
        try:
            fn(d)
        except FileNotFoundError as e:
            print('(missing: %s)' % e.filename)
        print()


if __name__ == '__main__':
    main()
