"""Where the examples draw: matplotlib's Agg backend into the folder of
argv[1] (default: the current one); without matplotlib they say so and
only print their numbers."""
import os
import sys


def pyplot():
    """matplotlib.pyplot on Agg, or None when it is not installed."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        return plt
    except ImportError:
        print("matplotlib not installed (Debian: python3-matplotlib): no "
              "figure")
        return None


def path(name):
    """The figure's path under argv[1] (default '.')."""
    folder = sys.argv[1] if len(sys.argv) > 1 else "."
    os.makedirs(folder, exist_ok=True)
    return os.path.join(folder, name)
