#!/usr/bin/env python3
"""The Python binding's overhead, in one run (docs/python.md):

  * Stepper.step (one Python call a step) and Stepper.run (one C call for
    a whole array of steps), against the C library's own figures
    (build/bench/bench_sampling, when built);
  * c2d (zoh, 1 ms) and Bode (1000 frequencies, all 36 input-output
    pairs) of the Ethon's model, against SciPy's cont2discrete and bode
    (36 single-pair calls: SciPy's bode takes one pair).

    PYTHONPATH=build/python python3 bench/bench_python.py [build]

Medians over repeated batches; timings are of this machine at this time.
"""
import os
import statistics
import subprocess
import sys
import time

import numpy as np

import kiwidrive as kd


def median_seconds(call, per_batch, batches=11):
    """The median over batches of the time per call, s."""
    times = []
    for _ in range(batches):
        start = time.perf_counter()
        for _ in range(per_batch):
            call()
        times.append((time.perf_counter() - start) / per_batch)
    return statistics.median(times)


def c_figures(build):
    """bench_sampling's step rates (million steps/s), or None."""
    program = os.path.join(build, "bench", "bench_sampling")
    if not os.path.exists(program):
        return None
    out = subprocess.run([program, "params/ethon.csv", "0.001"],
                         capture_output=True, text=True).stdout
    rates = {}
    for line in out.splitlines():
        for key in ("real-time step, one robot", "stepper_run, 1000 steps"):
            if line.startswith(key):
                rates[key] = float(line[40:].split()[0])
    return rates


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    sys_ = kd.model(kd.Params.builtin())
    d = sys_.c2d(1e-3)
    stepper = kd.Stepper(d)
    u = np.ones(3)
    step = median_seconds(lambda: stepper.step(u), 20000)
    y = np.empty(12)
    step_out = median_seconds(lambda: stepper.step(u, out=y), 20000)
    batch_u = np.ones((100000, 3))
    batch = median_seconds(lambda: stepper.run(batch_u), 1, 7) / 1e5
    rows = [("Stepper.step(u), one Python call a step", step * 1e9, "ns"),
            ("Stepper.step(u, out=y): no allocation", step_out * 1e9, "ns"),
            ("Stepper.run, 1e5 steps in one C call", batch * 1e9,
             "ns a step")]
    c = c_figures(build)
    if c:
        rows.append(("C: kiwi_stepper_step (bench_sampling)",
                     1e3 / c["real-time step, one robot"], "ns a step"))
        rows.append(("C: kiwi_stepper_run (bench_sampling)",
                     1e3 / c["stepper_run, 1000 steps"], "ns a step"))
    ours = median_seconds(lambda: sys_.c2d(1e-3), 200)
    rows.append(("c2d zoh 1 ms: kiwidrive", ours * 1e6, "us"))
    try:
        from scipy import signal
        abcd = (sys_.A, sys_.B, sys_.C, sys_.D)
        theirs = median_seconds(lambda: signal.cont2discrete(abcd, 1e-3), 200)
        rows.append(("c2d zoh 1 ms: scipy.signal.cont2discrete",
                     theirs * 1e6, "us"))
    except ImportError:
        signal = None
    w = np.logspace(-1, 5, 1000)
    ours = median_seconds(lambda: sys_.bode(w), 20)
    rows.append(("Bode, 1000 w x 36 pairs: kiwidrive", ours * 1e3, "ms"))
    if signal is not None:
        A, B, C, D = sys_.A, sys_.B, sys_.C, sys_.D
        pairs = [signal.StateSpace(A, B[:, [j]], C[[i], :], D[[i], [j]])
                 for i in range(12) for j in range(3)]

        def scipy_bode():
            for pair in pairs:
                signal.bode(pair, w)
        import warnings
        with warnings.catch_warnings():  # its ss2tf of the Ethon's pairs
            warnings.simplefilter("ignore")
            theirs = median_seconds(scipy_bode, 1, 5)
        rows.append(("Bode, 1000 w x 36 pairs: scipy.signal.bode",
                     theirs * 1e3, "ms"))
    print(f"kiwidrive {kd.__version__}, Python {sys.version.split()[0]}, "
          f"NumPy {np.__version__}")
    for label, value, unit in rows:
        print(f"{label:48s} {value:12.3f} {unit}")


if __name__ == "__main__":
    main()
