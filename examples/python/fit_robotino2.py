"""A fit and a validation on the measured Robotino 2 (data/robotino2): the
speed loop's gains kp_speed, ki_speed and kff_speed fitted on four gray
driving runs from a start 30 % off the shipped fit, then the start and
the fitted robot validated on four runs in other directions, which the
fit has not seen.

    python3 examples/python/fit_robotino2.py [FOLDER]
"""
import kiwidrive as kd
from _figure import path, pyplot

RUNS = "data/robotino2/driving/gray_exp{:02d}.csv"
fit_runs = [kd.Measurement.load(RUNS.format(k)) for k in (0, 1, 2, 3)]
held_out = [kd.Measurement.load(RUNS.format(k)) for k in (6, 7, 8, 9)]
free = ["kp_speed", "ki_speed", "kff_speed"]
start = kd.Params.load("params/robotino2-fitted.csv")
for name in free:
    start[name] *= 1.3
fitted, report = kd.fit(start, fit_runs, free, starts=1)
for name in free:
    print(f"{name:10s} {report['value'][name]:.5g} +- "
          f"{report['stderr'][name]:.2g} (start {start[name]:.5g})")
print(f"cost {report['start_cost']:.4g} -> {report['cost']:.4g}, "
      f"{report['evaluations']} simulations")
pooled = {}
for label, model in (("start", start), ("fitted", fitted)):
    errors = [kd.validate(model, run)[0]["speed_pooled"] for run in held_out]
    pooled[label] = sum(errors) / len(errors)
    print(f"{label:7s} on the held-out runs: speed error beyond quantisation "
          f"{100 * pooled[label]:.2f} % (mean of {len(errors)} runs)")
assert report["cost"] < report["start_cost"]
assert pooled["fitted"] < pooled["start"]

plt = pyplot()
if plt is not None:
    run = held_out[0]
    _, speed, _ = kd.validate(fitted, run)
    fig, ax = plt.subplots(figsize=(8, 4))
    for j in range(3):
        ax.plot(run.t, run[f"m{j + 1}vel"], ".", ms=3,
                label=f"motor {j + 1} measured")
        ax.plot(run.t, speed[:, j], label=f"motor {j + 1} fitted model")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("motor speed (rad/s)")
    ax.legend(fontsize=7)
    fig.savefig(path("fit_robotino2.png"), dpi=100)
    print("wrote", path("fit_robotino2.png"))
