"""What the gouge plotting scripts (plot_analysis.py, plot_sweep.py) share: saving a figure as
PNG and SVG, a note in an empty panel, plain tick labels on short log axes, reading an HDF5
attribute, and the one-line error exit (code 2)."""

import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import ticker  # noqa: E402

DPI = 150


def program() -> str:
    return pathlib.Path(sys.argv[0]).stem


def save(figure, directory: pathlib.Path, name: str) -> None:
    for suffix, options in ((".png", {"dpi": DPI}), (".svg", {})):
        path = directory / f"{name}{suffix}"
        figure.savefig(path, **options)
        print(f"{program()}: wrote {path}")
    plt.close(figure)


def note(axis, text: str) -> None:
    axis.text(0.5, 0.5, text, transform=axis.transAxes, ha="center", va="center", fontsize=10,
              color="0.3", bbox={"boxstyle": "round", "facecolor": "white", "edgecolor": "0.7"})


def plain_log_ticks(axis, which: str) -> None:
    """Tick labels 1, 2, 5, 10 rather than 10⁰ on a log axis spanning under ~2.5 decades."""
    target = axis.xaxis if which == "x" else axis.yaxis
    low, high = axis.get_xlim() if which == "x" else axis.get_ylim()
    if not (low > 0 and high > low) or np.log10(high / low) > 2.5:
        return
    subs = (1.0, 2.0, 5.0) if np.log10(high / low) > 1.0 else (1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0)
    target.set_major_locator(ticker.LogLocator(subs=subs))
    target.set_major_formatter(ticker.FuncFormatter(lambda value, _: f"{value:g}"))
    target.set_minor_formatter(ticker.NullFormatter())


def attribute(group, name: str, default: float = math.nan) -> float:
    """A scalar attribute of an HDF5 group as a float; `default` when absent or not a number."""
    if group is None or name not in group.attrs:
        return default
    try:
        return float(np.asarray(group.attrs[name]).reshape(-1)[0])
    except (TypeError, ValueError, IndexError):
        return default


def first_line(error: Exception) -> str:
    lines = str(error).strip().splitlines()
    return lines[0] if lines else type(error).__name__


def fail(message: str) -> None:
    print(f"{program()}: {message}", file=sys.stderr)
    sys.exit(2)
