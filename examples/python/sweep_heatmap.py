"""A sweep turned into a heat map: the Robotino's slowest pole over a grid
of the motor resistance R_1 and the gear n_2, computed on every core by
kd.Sweep.run (the rows in sample order).

    python3 examples/python/sweep_heatmap.py [FOLDER]
"""
import numpy as np

import kiwidrive as kd
from _figure import path, pyplot

R = np.linspace(4.0, 8.0, 9)
N = np.linspace(0.05, 0.08, 7)
spec = ('{"params": "params/robotino.csv", "vary": {'
        f'"R_1": {{"grid": {list(R)}}}, "n_2": {{"grid": {list(N)}}}}}, '
        '"metrics": ["poles"]}')
sweep = kd.Sweep(spec)
values, status = sweep.run()
assert np.all(status == 0)
col = sweep.columns.index("pole_slowest")
grid = values[:, col].reshape(R.size, N.size)  # the last grid runs fastest
print(f"{sweep.samples} samples; slowest pole from {grid.max():.3g} to "
      f"{grid.min():.3g} 1/s")

plt = pyplot()
if plt is not None:
    fig, ax = plt.subplots(figsize=(6, 4))
    image = ax.imshow(grid, origin="lower", aspect="auto",
                      extent=[N[0], N[-1], R[0], R[-1]])
    fig.colorbar(image, label="slowest pole (1/s)")
    ax.set_xlabel("n_2")
    ax.set_ylabel("R_1 (ohm)")
    fig.savefig(path("sweep_heatmap.png"), dpi=100)
    print("wrote", path("sweep_heatmap.png"))
