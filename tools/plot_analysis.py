#!/usr/bin/env python3
"""Figures of a gouge run's analysis: RUN_DIR/plots/<name>.png and .svg.

    tools/plot_analysis.py RUN_DIR

Reads RUN_DIR/run.h5 (runtime/RUN.md) and RUN_DIR/analysis.h5, group /analysis
(tools/analysis/README.md; `gouge analyze --plots` runs this script), in the
manner of Wang et al., "On the effect of grain fragmentation on frictional
instabilities in faults with granular gouge":

  friction_thickness  friction mu and layer thickness against shear time, the
                      analysis window shaded, slip events in red, fragmentation
                      events as circles of area proportional to the grains
                      broken, coloured by their type (paper Fig. 9a)
  psd                 cumulative size distribution N(>= d) of a few snapshots,
                      log-log, with the power-law fit N ~ d^-D of the last one
  slip_sizes          number of slip events with a friction drop >= d mu, for
                      both thresholds (paper Fig. 7)
  forces              cumulative distributions of the grain-grain normal and
                      tangential contact forces (first and last snapshot), and
                      the mean forces and coordination over the shear
  slices              a slice through the middle of the layer's width in the
                      last snapshot, coloured by diameter and by octahedral
                      shear stress (paper Figs 3e-g, 11)

Times are shear time: seconds since shearing began. Exit code 2 when run.h5 or
analysis.h5 is missing or unreadable. Needs h5py, numpy and matplotlib (Debian:
python3-h5py, python3-matplotlib; run it with /usr/bin/python3 when another
python3 comes first on PATH).
"""
import argparse
import pathlib

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection, LineCollection  # noqa: E402
from matplotlib.colors import LogNorm, Normalize  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from plot_common import attribute, fail, first_line, note, plain_log_ticks, save  # noqa: E402

SHEARING = 2
PLATE = 2  # material of the plate spheres
# Fragmentation event types (tools/analysis/include/gouge/analysis/breakage_slip.hpp).
TYPES = {
    0: ("0: no slip follows", "tab:gray"),
    1: ("1: triggers a microslip", "gold"),
    2: ("2: triggers a slip", "tab:purple"),
    3: ("3: follows a slip", "tab:blue"),
}


class InputError(Exception):
    """A missing or unreadable input file: exit code 2."""



# --- reading ---------------------------------------------------------------------------------


def values(group, name: str, dtype=float) -> np.ndarray:
    """A dataset of the group as an array; empty when it is absent or has no data."""
    if group is None or name not in group:
        return np.zeros(0, dtype=dtype)
    data = group[name]
    if data.shape is None:  # null dataspace: an empty vector
        return np.zeros(0, dtype=dtype)
    return np.asarray(data[()], dtype=dtype)



def read_events(analysis, name: str, threshold_default: float) -> dict:
    group = analysis.get(name)
    events = {
        field: values(group, field)
        for field in ("start_time", "end_time", "friction_drop", "broken")
    }
    # The threshold of the group itself if it carries one, else the /analysis attribute.
    events["threshold"] = attribute(group, "threshold", threshold_default)
    return events


def read_run(path: pathlib.Path) -> dict:
    if not path.is_file():
        raise InputError(f"{path} does not exist; give the directory of a gouge run")
    try:
        with h5py.File(path, "r") as run:
            if "series" not in run:
                raise InputError(f"{path} has no /series: not a gouge run file")
            series = {name: np.asarray(data[()]) for name, data in run["series"].items()}
            snapshot = None
            snapshots = run.get("snapshots")
            names = sorted((n for n in snapshots if n.isdigit()), key=int) if snapshots is not None else []
            if names:
                group = snapshots[names[-1]]
                snapshot = {
                    field: np.asarray(group[field][()])
                    for field in ("position", "radius", "octahedral_stress", "material")
                    if field in group
                }
                snapshot["name"] = names[-1]
                snapshot["time"] = attribute(group, "time")
                snapshot["step"] = attribute(group, "step")
    except OSError as error:
        raise InputError(f"{path} is unreadable: {first_line(error)}") from error
    for column in ("time", "phase", "friction", "thickness"):
        if column not in series:
            raise InputError(f"{path}: /series has no column {column!r}")
    return {"series": series, "snapshot": snapshot}


def read_analysis(path: pathlib.Path) -> dict:
    if not path.is_file():
        raise InputError(f"{path} does not exist; run `gouge analyze {path.parent}` first")
    try:
        with h5py.File(path, "r") as file:
            analysis = file.get("analysis")
            if not isinstance(analysis, h5py.Group):
                raise InputError(f"{path} has no group /analysis: not a gouge analysis file")
            a = {
                name: attribute(analysis, name)
                for name in ("shear_start_time", "window_start", "window_end", "threshold",
                             "major_threshold", "run_end")
            }
            if not np.isfinite(a["shear_start_time"]):
                raise InputError(f"{path}: /analysis has no attribute shear_start_time")
            a["slips"] = read_events(analysis, "slips", a["threshold"])
            a["major_slips"] = read_events(analysis, "major_slips", a["major_threshold"])
            fragmentation = analysis.get("fragmentation")
            a["fragmentation"] = {
                "time": values(fragmentation, "time"),
                "broken": values(fragmentation, "broken"),
                "type": values(fragmentation, "type", int),
            }
            psd = analysis.get("psd")
            a["psd"] = {
                name: values(psd, name)
                for name in ("time", "diameter", "cumulative", "fractal_dimension",
                             "fractal_dimension_error", "fit_min", "fit_max")
            }
            forces = analysis.get("forces")
            a["forces"] = {
                name: values(forces, name)
                for name in ("time", "normal_edges", "tangential_edges", "normal_cumulative",
                             "tangential_cumulative", "mean_normal", "mean_tangential",
                             "coordination")
            }
    except OSError as error:
        raise InputError(f"{path} is unreadable: {first_line(error)}") from error
    return a


# --- helpers ---------------------------------------------------------------------------------



def time_text(time: float, span: float) -> str:
    """A shear time with as many decimals as the run's length calls for (0.0034 s, 0.25 s)."""
    if not np.isfinite(time):
        return "? s"
    decimals = 2 if not (np.isfinite(span) and span > 0) else max(0, 2 - int(np.floor(np.log10(span) + 1e-6)))
    return f"{time:.{decimals}f} s"


def spread(count: int, wanted: int) -> np.ndarray:
    """Up to `wanted` indices spread evenly over range(count), first and last included."""
    if count <= 0:
        return np.zeros(0, dtype=int)
    return np.unique(np.round(np.linspace(0, count - 1, min(count, wanted))).astype(int))


def shearing_rows(series: dict, shear_start: float) -> dict:
    rows = series["phase"] == SHEARING
    s = {name: column[rows] for name, column in series.items() if column.shape == rows.shape}
    s["shear_time"] = s["time"] - shear_start
    return s



def cumulative_rows(matrix: np.ndarray, columns: int) -> np.ndarray:
    """[s, b] data as a 2-D array (an empty or flat one reshaped when it can be)."""
    if matrix.ndim == 2:
        return matrix
    if columns > 0 and matrix.size % columns == 0:
        return matrix.reshape(-1, columns)
    return np.zeros((0, columns))


# --- figures ---------------------------------------------------------------------------------


def friction_thickness(s: dict, a: dict, title: str):
    t = s["shear_time"]
    friction = s["friction"]
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True,
                                         gridspec_kw={"height_ratios": [3, 2]})
    for axis in (top, bottom):
        if np.isfinite(a["window_start"]) and np.isfinite(a["window_end"]):
            axis.axvspan(a["window_start"], a["window_end"], color="tab:blue", alpha=0.07, lw=0)
        axis.grid(alpha=0.3)
    top.plot(t, friction, lw=0.7, color="black", zorder=2)
    bottom.plot(t, s["thickness"] * 1e3, lw=0.8, color="tab:green")

    handles = [Line2D([], [], color="black", lw=0.7, label="friction")]
    if np.isfinite(a["window_start"]) and np.isfinite(a["window_end"]):
        handles.append(plt.Rectangle((0, 0), 1, 1, color="tab:blue", alpha=0.15,
                                     label=f"analysis window {a['window_start']:.3g}–{a['window_end']:.3g} s"))
    slips = a["slips"]
    if slips["start_time"].size:
        # Each event's span (first peak to last trough) as a bar along the top of the panel, and
        # a marker at its last trough on the curve.
        spans = zip(slips["start_time"], slips["end_time"])
        bars = LineCollection([[(start, 0.97), (end, 0.97)] for start, end in spans],
                              transform=top.get_xaxis_transform(), color="red", lw=4, zorder=3)
        top.add_collection(bars, autolim=False)
        trough = np.interp(slips["end_time"], t, friction)
        top.plot(slips["end_time"], trough, ls="none", marker="v", ms=5, color="red",
                 markeredgecolor="darkred", markeredgewidth=0.4, zorder=6)
        handles.append(Line2D([], [], color="red", lw=4,
                              label=f"slip events ({slips['start_time'].size}, Δμ > {slips['threshold']:.3g}): span"))
        handles.append(Line2D([], [], ls="none", marker="v", ms=5, color="red", markeredgecolor="darkred",
                              markeredgewidth=0.4, label="slip event: its last trough"))
    else:
        handles.append(Line2D([], [], ls="none", label=f"no slip events (Δμ > {slips['threshold']:.3g})"))

    fragmentation = a["fragmentation"]
    time, broken, kind = fragmentation["time"], fragmentation["broken"], fragmentation["type"]
    if time.size:
        # Marker area (points²) proportional to the grains broken: the largest pass about 250,
        # but a single grain no smaller than 3 (its circle stays visible; large passes grow).
        per_grain = min(40.0, max(3.0, 250.0 / max(1.0, broken.max())))
        mu = np.interp(time, t, friction)
        for k, (label, colour) in TYPES.items():
            chosen = kind == k
            top.scatter(time[chosen], mu[chosen], s=per_grain * broken[chosen], facecolor=colour,
                        edgecolor="black", linewidth=0.4, alpha=0.75, zorder=5)
            handles.append(Line2D([], [], ls="none", marker="o", ms=7, markerfacecolor=colour,
                                  markeredgecolor="black", markeredgewidth=0.4,
                                  label=f"{label} ({chosen.sum()})"))
        for count in sorted({1, int(broken.max())}):
            handles.append(Line2D([], [], ls="none", marker="o", ms=min(20.0, np.sqrt(per_grain * count)),
                                  markerfacecolor="none", markeredgecolor="black", markeredgewidth=0.6,
                                  label=f"{count} grain{'s' if count > 1 else ''} broken in one pass"))
    else:
        handles.append(Line2D([], [], ls="none", label="no fragmentation events in the window"))
    # Room above the curve for the bars of the slip events.
    low, high = np.nanmin(friction), np.nanmax(friction)
    top.set_ylim(min(0.0, low) - 0.02 * (high - low), high + 0.12 * (high - min(0.0, low)))
    top.set_ylabel("friction $\\mu = F_x/F_y$")
    top.set_title(f"Friction and thickness — {title}", fontsize=11)
    bottom.set_ylabel("thickness (mm)")
    bottom.ticklabel_format(axis="y", useOffset=False)
    bottom.set_xlabel("shear time (s)")
    top.set_xlim(min(t[0], 0.0), t[-1])
    # The legend below the panels, where it hides nothing.
    columns = 3
    rows = -(-len(handles) // columns)
    figure.legend(handles=handles, fontsize=8, loc="lower center", ncol=columns, frameon=False)
    height = figure.get_figheight()
    figure.tight_layout(rect=(0, min(0.4, (0.22 * rows + 0.05) / height), 1, 1))
    return figure


def psd(a: dict, title: str):
    p = a["psd"]
    diameter = p["diameter"] * 1e6  # µm
    cumulative = cumulative_rows(p["cumulative"], diameter.size)
    figure, axis = plt.subplots(figsize=(7, 5.5))
    axis.set_title(f"Grain size distribution — {title}", fontsize=11)
    axis.set_xlabel("diameter d (µm)")
    axis.set_ylabel("N(≥ d): grains and fragments at least d")
    if diameter.size == 0 or cumulative.shape[0] == 0:
        note(axis, "no snapshots in the analysis")
        return figure
    chosen = spread(cumulative.shape[0], 5)
    colours = plt.cm.viridis(np.linspace(0.0, 0.85, chosen.size))
    dimension = p["fractal_dimension"]
    error = p["fractal_dimension_error"]
    for colour, k in zip(colours, chosen):
        n = np.where(cumulative[k] > 0, cumulative[k], np.nan)
        time = p["time"][k] if k < p["time"].size else np.nan
        label = f"t = {time_text(time, a['run_end'])}"
        if k < dimension.size and np.isfinite(dimension[k]):
            label += f", D = {dimension[k]:.2f}"
        axis.plot(diameter, n, marker="o", ms=2.5, lw=1.0, color=colour, label=label)
    # The power-law fit of the last snapshot (or of the latest one that has a fit).
    fitted = [k for k in chosen if k < dimension.size and np.isfinite(dimension[k])]
    if fitted:
        k = fitted[-1]
        lower, upper = p["fit_min"][k] * 1e6, p["fit_max"][k] * 1e6
        inside = (diameter >= lower * (1 - 1e-9)) & (diameter <= upper * (1 + 1e-9)) & (cumulative[k] > 0)
        if inside.any():
            # The prefactor is not stored: the least-squares one for the stored D.
            log_c = np.mean(np.log(cumulative[k][inside]) + dimension[k] * np.log(diameter[inside]))
            d_line = np.geomspace(lower, upper, 50)
            err = error[k] if k < error.size else np.nan
            when = time_text(p["time"][k], a["run_end"])
            axis.plot(d_line, np.exp(log_c) * d_line ** -dimension[k], color="tab:red", lw=2.0, ls="--",
                      label=f"fit t = {when}: D = {dimension[k]:.2f} ± {err:.2f}\nover {lower:.3g}–{upper:.3g} µm")
            for edge in (lower, upper):
                axis.axvline(edge, color="tab:red", lw=0.6, ls=":")
    else:
        axis.plot([], [], ls="none", label="no power-law fit (no fragments yet)")
    axis.set_xscale("log")
    axis.set_yscale("log")
    plain_log_ticks(axis, "x")
    plain_log_ticks(axis, "y")
    axis.grid(alpha=0.3, which="major")
    axis.grid(alpha=0.1, which="minor")
    axis.legend(fontsize=8, loc="lower left")
    figure.tight_layout()
    return figure


def slip_sizes(a: dict, title: str):
    figure, axis = plt.subplots(figsize=(7, 5))
    axis.set_title(f"Slip sizes — {title}", fontsize=11)
    axis.set_xlabel("friction drop Δμ")
    axis.set_ylabel("number of slip events with drop ≥ Δμ")
    thresholds = []
    most = 0
    largest = 0.0
    for name, colour, marker in (("slips", "tab:blue", "o"), ("major_slips", "tab:red", "s")):
        events = a[name]
        threshold = events["threshold"]
        thresholds.append((threshold, colour))
        drops = np.sort(events["friction_drop"][np.isfinite(events["friction_drop"])])
        label = f"{name.replace('_', ' ')} (Δμ > {threshold:.3g}): {drops.size}"
        if drops.size:
            count = np.arange(drops.size, 0, -1)  # N(>= drops[i])
            axis.step(drops, count, where="post", color=colour, lw=1.0)
            axis.plot(drops, count, ls="none", marker=marker, ms=4, color=colour, label=label)
            most = max(most, drops.size)
            largest = max(largest, drops[-1])
        else:
            axis.plot([], [], ls="none", marker=marker, color=colour, label=label)
    for threshold, colour in thresholds:
        if np.isfinite(threshold):
            axis.axvline(threshold, color=colour, ls="--", lw=1.0)
            largest = max(largest, threshold)
    axis.set_yscale("log")
    if most == 0:
        axis.set_ylim(0.8, 10)
        note(axis, "no slip events in the analysis window")
    else:
        axis.set_ylim(0.8, most * 1.5)
    plain_log_ticks(axis, "y")
    axis.set_xlim(0, largest * 1.1 if largest > 0 else 0.1)
    axis.grid(alpha=0.3, which="both")
    axis.legend(fontsize=8, loc="upper right", title="dashed: thresholds", title_fontsize=8)
    figure.tight_layout()
    return figure


def forces(s: dict, a: dict, title: str):
    f = a["forces"]
    figure = plt.figure(figsize=(10, 8.5))
    grid = figure.add_gridspec(2, 2, height_ratios=[1, 1])
    panels = [figure.add_subplot(grid[0, 0]), figure.add_subplot(grid[0, 1])]
    figure.suptitle(f"Contact forces — {title}", fontsize=11)
    for axis, kind, letter in zip(panels, ("normal", "tangential"), "ab"):
        edges = f[f"{kind}_edges"]
        cumulative = cumulative_rows(f[f"{kind}_cumulative"], edges.size)
        axis.set_title(f"({letter}) {kind} force, grain–grain contacts", fontsize=10)
        axis.set_xlabel(f"{kind} force f (N)")
        axis.set_ylabel(f"contacts with {kind} force ≥ f")
        if edges.size == 0 or cumulative.shape[0] == 0:
            note(axis, "no snapshots in the analysis")
            continue
        chosen = [0, cumulative.shape[0] - 1] if cumulative.shape[0] > 1 else [0]
        for k, colour in zip(chosen, ("tab:blue", "tab:red")):
            time = f["time"][k] if k < f["time"].size else np.nan
            n = np.where(cumulative[k] > 0, cumulative[k], np.nan)
            which = "first" if k == 0 and len(chosen) > 1 else "last"
            label = f"{which} snapshot, t = {time_text(time, a['run_end'])}"
            if not np.isfinite(n).any():
                label += f":\nnone ≥ {edges[0]:.2g} N"
            axis.plot(edges, n, color=colour, lw=1.2, marker="o", ms=2, label=label)
        axis.set_xscale("log")
        axis.set_yscale("log")
        axis.grid(alpha=0.3, which="major")
        axis.legend(fontsize=8, loc="lower left")

    axis = figure.add_subplot(grid[1, :])
    axis.set_title("(c) mean contact forces and coordination during shear", fontsize=10)
    t = s["shear_time"]
    handles = []
    for column, colour, label in (("mean_normal_force", "tab:blue", "mean normal force"),
                                  ("mean_tangential_force", "tab:orange", "mean tangential force")):
        if column in s:
            handles += axis.plot(t, s[column], lw=0.8, color=colour, label=f"{label} (all contacts)")
    for name, colour, label in (("mean_normal", "tab:blue", "normal"),
                                ("mean_tangential", "tab:orange", "tangential")):
        if f[name].size and f["time"].size == f[name].size:
            handles += axis.plot(f["time"], f[name], ls="none", marker="D", ms=3.5, color=colour,
                                 markeredgecolor="black", markeredgewidth=0.5,
                                 label=f"{label}, grain–grain, snapshots")
    axis.set_xlabel("shear time (s)")
    axis.set_ylabel("mean force (N)")
    axis.grid(alpha=0.3)
    if "coordination" in s:
        twin = axis.twinx()
        handles += twin.plot(t, s["coordination"], lw=0.8, color="tab:green", label="coordination (all contacts)")
        if f["coordination"].size and f["time"].size == f["coordination"].size:
            handles += twin.plot(f["time"], f["coordination"], ls="none", marker="D", ms=3.5, color="tab:green",
                                 markeredgecolor="black", markeredgewidth=0.5,
                                 label="coordination, grain–grain, snapshots")
        twin.set_ylabel("coordination (contacts per grain)", color="tab:green")
        twin.tick_params(axis="y", colors="tab:green")
    if handles:
        # Below the panel: the twin axis would draw over a legend inside it.
        axis.legend(handles=handles, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16),
                    ncol=3, frameon=False)
    else:
        note(axis, "the run's series has no mean force columns")
    if t.size:
        axis.set_xlim(min(t[0], 0.0), t[-1])
    figure.tight_layout()
    return figure


def slices(snapshot, shear_start: float, run_end: float, title: str):
    if snapshot is None or not {"position", "radius", "material"} <= snapshot.keys():
        figure, axis = plt.subplots(figsize=(10, 3))
        axis.set_title(f"Slice through the layer — {title}", fontsize=11)
        axis.set_xticks([])
        axis.set_yticks([])
        note(axis, "the run has no snapshots")
        return figure
    position = snapshot["position"].reshape(-1, 3)
    radius = snapshot["radius"]
    material = snapshot["material"]
    z = position[:, 2]
    z_mid = 0.5 * (z.min() + z.max())
    distance = np.abs(z - z_mid)
    cut = distance < radius
    section = np.sqrt(np.maximum(radius[cut] ** 2 - distance[cut] ** 2, 0.0))
    xy = position[cut, :2] * 1e3  # mm
    plate = material[cut] == PLATE
    grain = ~plate
    diameter = 2e6 * radius[cut]  # µm, of the particle (not of its section)
    q = snapshot.get("octahedral_stress", np.full(radius.shape, np.nan))[cut] * 1e-6  # MPa
    time = snapshot["time"] - shear_start
    extent = section.max() * 1e3 if section.size else 0.0
    x_range = (xy[:, 0].min() - extent, xy[:, 0].max() + extent) if xy.size else (0.0, 1.0)
    y_range = (xy[:, 1].min() - extent, xy[:, 1].max() + extent) if xy.size else (0.0, 1.0)
    # Size the figure to the layer: panels of equal aspect, little blank between them.
    width = 12.0 if x_range[1] - x_range[0] > 6 * (y_range[1] - y_range[0]) else 10.0
    panel = (width - 2.0) * (y_range[1] - y_range[0]) / max(x_range[1] - x_range[0], 1e-12)
    figure, panels = plt.subplots(2, 1, figsize=(width, min(14.0, 2 * max(panel, 1.0) + 1.8)), sharex=True)
    figure.suptitle(f"Slice |z − {z_mid * 1e3:.3f} mm| < r, snapshot {snapshot['name']} "
                    f"at t = {time_text(time, run_end)} — {title}", fontsize=11)

    def circles(axis, chosen, **style):
        collection = EllipseCollection(2 * section[chosen] * 1e3, 2 * section[chosen] * 1e3, 0.0,
                                       units="xy", offsets=xy[chosen], offset_transform=axis.transData,
                                       edgecolors="black", linewidths=0.15, **style)
        axis.add_collection(collection)
        return collection

    grain_d = diameter[grain]
    if grain_d.size and grain_d.max() > 3 * grain_d.min():
        d_norm = LogNorm(grain_d.min(), grain_d.max())
    else:
        d_norm = Normalize(grain_d.min() if grain_d.size else 0, grain_d.max() if grain_d.size else 1)
    finite_q = q[grain][np.isfinite(q[grain])]
    q_norm = Normalize(0.0, np.percentile(finite_q, 99) if finite_q.size else 1.0)
    for axis, data, norm, cmap, label in (
            (panels[0], diameter, d_norm, "viridis", "diameter (µm)"),
            (panels[1], q, q_norm, "inferno_r", "octahedral shear stress q (MPa)")):
        circles(axis, plate, facecolors="0.75")
        collection = circles(axis, grain, cmap=cmap, norm=norm)
        collection.set_array(data[grain])
        clipped = norm is q_norm and finite_q.size and finite_q.max() > q_norm.vmax
        colorbar = figure.colorbar(collection, ax=axis, pad=0.01, fraction=0.05,
                                   extend="max" if clipped else "neither")
        colorbar.set_label(label, fontsize=9)
        axis.set_aspect("equal")
        axis.set_ylabel("y (mm)")
        axis.set_xlim(*x_range)
        axis.set_ylim(*y_range)
    panels[0].set_title(f"coloured by diameter; plate spheres grey ({grain.sum()} grains cut)", fontsize=9)
    top_q = f"; scale clipped at the 99th percentile, largest {finite_q.max():.3g} MPa" \
        if finite_q.size and finite_q.max() > q_norm.vmax else ""
    panels[1].set_title(f"coloured by octahedral shear stress; plate spheres grey{top_q}", fontsize=9)
    panels[1].set_xlabel("x, shear direction (mm)")
    figure.tight_layout()
    return figure


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_directory", type=pathlib.Path)
    arguments = parser.parse_args()
    directory = arguments.run_directory
    try:
        run = read_run(directory / "run.h5")
        analysis = read_analysis(directory / "analysis.h5")
    except InputError as error:
        fail(str(error))
    title = directory.resolve().name
    s = shearing_rows(run["series"], analysis["shear_start_time"])
    if s["time"].size < 2:
        fail(f"{directory / 'run.h5'} has fewer than two series rows while shearing")
    output = directory / "plots"
    output.mkdir(exist_ok=True)
    if not np.isfinite(analysis["run_end"]):
        analysis["run_end"] = float(s["shear_time"][-1])
    save(friction_thickness(s, analysis, title), output, "friction_thickness")
    save(psd(analysis, title), output, "psd")
    save(slip_sizes(analysis, title), output, "slip_sizes")
    save(forces(s, analysis, title), output, "forces")
    save(slices(run["snapshot"], analysis["shear_start_time"], analysis["run_end"], title), output, "slices")


if __name__ == "__main__":
    main()
