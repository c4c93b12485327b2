"""The figures of docs/validation.md part 2: each held-out driving run's
wheel angles, measured (the logged speeds, their spikes out as kiwi's
--despike 3 takes them, integrated by the trapezoidal rule) against the
model's (its speeds from the logged duties, kiwi validate --output-csv,
integrated alike, never filtered).

  python3 figures.py KIWI OUT.png RUN:PARAMS [RUN:PARAMS ...]

RUN is a log of data/udea-kiwi, PARAMS the fold's fitted file that never
saw it. Run by make.sh with PYTHONPATH at the built kiwidrive package."""
import os
import subprocess
import sys
import tempfile

import numpy as np

import kiwidrive as kd

QUANTUM = 2.38  # rad/s, the encoders' step: never a spike (kiwi's rule)


def angles(t, w):
    """The speeds (rows, wheels) integrated from 0, rad."""
    steps = 0.5 * (w[1:] + w[:-1]) * np.diff(t)[:, None]
    return np.vstack([np.zeros((1, w.shape[1])), np.cumsum(steps, axis=0)])


def one_run(kiwi, run, params):
    raw = kd.Measurement.load(run, format="udea")  # repeated stamps out
    t = raw.t
    speeds = ["w1", "w2", "w3"]
    clean, _ = raw.hampel(speeds, k=3.0, min_deviation=QUANTUM)
    measured = np.column_stack([clean[n] for n in speeds])
    with tempfile.TemporaryDirectory() as folder:
        out = os.path.join(folder, "sim.csv")
        subprocess.run([kiwi, "validate", "--data", run, "--params", params,
                        "--output-csv", out], check=True,
                       stdout=subprocess.DEVNULL)
        model = np.loadtxt(out, delimiter=",", skiprows=1)
    if model.shape[0] != t.size or not np.allclose(model[:, 0], t):
        sys.exit(f"{run}: the model's rows are not the log's")
    a_meas, a_model = angles(t, measured), angles(t, model[:, 1:4])
    pooled = np.sqrt(np.sum((a_model - a_meas) ** 2) / np.sum(a_meas ** 2))
    return t, a_meas, a_model, pooled


def main():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    kiwi, png, pairs = sys.argv[1], sys.argv[2], sys.argv[3:]
    fig, axes = plt.subplots(len(pairs), 1, figsize=(7.5, 2.4 * len(pairs)),
                             sharex=True, squeeze=False)
    colours = plt.get_cmap("viridis")(np.linspace(0.0, 0.8, 3))
    for ax, pair in zip(axes[:, 0], pairs):
        run, params = pair.split(":", 1)
        t, a_meas, a_model, pooled = one_run(kiwi, run, params)
        for j in range(3):
            ax.plot(t, a_meas[:, j], color=colours[j], lw=1.6,
                    label=f"wheel {j + 1}, measured")
            ax.plot(t, a_model[:, j], color=colours[j], lw=1.0, ls="--",
                    label=f"wheel {j + 1}, model")
        ax.set_title(f"{os.path.basename(run)} (held out): angle_pooled "
                     f"{100 * pooled:.1f} %", fontsize=9)
        ax.set_ylabel("wheel angle (rad)")
        ax.grid(alpha=0.3)
        print(f"{os.path.basename(run)}: angle_pooled {pooled:.4f}")
    axes[-1, 0].set_xlabel("time (s)")
    axes[0, 0].legend(fontsize=7, ncol=3, loc="upper center",
                      bbox_to_anchor=(0.5, 1.45), frameon=False)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
