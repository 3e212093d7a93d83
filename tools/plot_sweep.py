#!/usr/bin/env python3
"""Figures of a gouge sweep against the critical strength q_crit: SWEEP_DIR/plots/<name>.png and .svg.

    tools/plot_sweep.py SWEEP_DIR

Reads SWEEP_DIR/aggregate.csv (one row per finished run, SI units), SWEEP_DIR/manifest.json
(jobs/README.md) and each run's SWEEP_DIR/runs/<run>/analysis.h5, group /analysis
(tools/analysis/README.md; `gouge sweep` runs this script when the table is written), in the
manner of Wang et al., "On the effect of grain fragmentation on frictional instabilities in
faults with granular gouge":

  slip_counts      slip events in the analysis window per q_crit (blue) and those with grain
                   breakage (red), the percentage with breakage on the red bar (paper Fig. 6)
  slip_sizes       number of slip events with a friction drop >= d mu, one line per run coloured
                   by q_crit: (a) all slip events (threshold), (b) major ones (paper Fig. 7)
  versus_strength  mean friction, mean layer thickness, slip recurrence time (mean, standard
                   deviation as error bars), mean friction drop, grains broken and final fractal
                   dimension against q_crit (paper Fig. 8)

q_crit is a categorical axis in ascending order, inf ("∞", no breakage) last. When several runs
share a q_crit, axes whose key ends in "seed" are taken as repetitions: a bar or point is their
mean and each run is drawn as a dot. Other axes (a second physical parameter) are kept apart:
grouped bars labelled by their values in Fig. 6, lines or markers of their own in Figs. 7 and 8.
Empty cells of the table are undefined values and are left out (marked "no value").

Exit code 2 when aggregate.csv or manifest.json is missing or unreadable, or the table has no
runs; a run whose analysis.h5 is missing or unreadable is reported on stderr and left out of
slip_sizes. Needs h5py, numpy and matplotlib (Debian: python3-h5py, python3-matplotlib; run it
with /usr/bin/python3 when another python3 comes first on PATH).
"""
import argparse
import csv
import json
import math
import pathlib
import sys
import textwrap

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import ticker  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

from plot_common import attribute, fail, first_line, note, plain_log_ticks, save  # noqa: E402

STRENGTH_AXIS = "breakage.critical_strength"
BLUE, RED = "tab:blue", "tab:red"
LINESTYLES = ("-", "--", ":", "-.")
MARKERS = ("o", "s", "^", "D", "v", "P")
MAX_CONDITIONS = 6  # more combinations of the other axes than this are pooled
NUMERIC = ("critical_strength", "slips", "slips_with_breakage", "percent_with_breakage",
           "major_slips", "friction_mean", "thickness_mean", "recurrence_mean",
           "recurrence_deviation", "mean_drop", "grains_broken", "fractal_dimension")


class InputError(Exception):
    """A missing or unreadable input file: exit code 2."""



def warn(message: str) -> None:
    print(f"plot_sweep: warning: {message}", file=sys.stderr)



# --- reading ---------------------------------------------------------------------------------


def number(text: str) -> float:
    """A cell of the table: a number, "inf", or NaN for an empty (undefined) or unparsable one."""
    text = (text or "").strip()
    if not text:
        return math.nan
    try:
        return float(text)
    except ValueError:
        return math.nan


def strength_from_text(text: str) -> float:
    """q_crit in Pa from an axis value such as "25 MPa", "4e7 Pa" or "inf"; NaN if it is none."""
    parts = (text or "").strip().split()
    if not parts:
        return math.nan
    scale = {"pa": 1.0, "kpa": 1e3, "mpa": 1e6, "gpa": 1e9}
    if len(parts) == 2 and parts[1].lower() in scale:
        return number(parts[0]) * scale[parts[1].lower()]
    return number(parts[0]) if len(parts) == 1 else math.nan


def read_table(path: pathlib.Path) -> tuple:
    """The rows of aggregate.csv and its axis keys (the columns between run and critical_strength)."""
    if not path.is_file():
        raise InputError(f"{path} does not exist; give the directory of a finished `gouge sweep`")
    try:
        with path.open(newline="", encoding="utf-8") as file:
            reader = csv.DictReader(file)
            header = list(reader.fieldnames or [])
            records = list(reader)
    except (OSError, UnicodeDecodeError, csv.Error) as error:
        raise InputError(f"{path} is unreadable: {first_line(error)}") from error
    if not header:
        raise InputError(f"{path} is empty: not a gouge sweep table")
    for column in ("run", "critical_strength"):
        if column not in header:
            raise InputError(f"{path} has no column {column!r}: not a gouge sweep table")
    axis_keys = header[header.index("run") + 1:header.index("critical_strength")]
    missing = [c for c in NUMERIC if c not in header]
    if missing:
        warn(f"{path} has no column {', '.join(missing)}; drawn as undefined")
    rows = []
    for record in records:
        run = (record.get("run") or "").strip()
        if not run:
            continue
        row = {"run": run, "axes": {key: (record.get(key) or "").strip() for key in axis_keys}}
        for column in NUMERIC:
            row[column] = number(record.get(column, ""))
        if math.isnan(row["critical_strength"]):
            row["critical_strength"] = strength_from_text(row["axes"].get(STRENGTH_AXIS, ""))
        rows.append(row)
    return rows, axis_keys


def read_manifest(path: pathlib.Path) -> dict:
    if not path.is_file():
        raise InputError(f"{path} does not exist; give the directory of a `gouge sweep`")
    try:
        manifest = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as error:
        raise InputError(f"{path} is unreadable: {first_line(error)}") from error
    if not isinstance(manifest, dict) or not isinstance(manifest.get("runs", []), list):
        raise InputError(f"{path} is not a gouge sweep manifest")
    return manifest


def dataset(group, name: str) -> np.ndarray:
    if group is None or name not in group:
        return np.zeros(0)
    data = group[name]
    if data.shape is None:  # null dataspace: an empty vector
        return np.zeros(0)
    return np.asarray(data[()], dtype=float).reshape(-1)



def read_analysis(path: pathlib.Path):
    """Friction drops and thresholds of a run's analysis.h5; None (with a warning) if unreadable."""
    if not path.is_file():
        warn(f"{path} does not exist; the run is left out of slip_sizes")
        return None
    try:
        with h5py.File(path, "r") as file:
            analysis = file.get("analysis")
            if not isinstance(analysis, h5py.Group):
                warn(f"{path} has no group /analysis; the run is left out of slip_sizes")
                return None
            result = {name: attribute(analysis, name)
                      for name in ("threshold", "major_threshold", "window_start", "window_end")}
            for name, threshold in (("slips", "threshold"), ("major_slips", "major_threshold")):
                group = analysis.get(name)
                drops = dataset(group, "friction_drop")
                result[name] = np.sort(drops[np.isfinite(drops)])
                own = attribute(group, "threshold")  # the group's own threshold, when it has one
                if math.isfinite(own):
                    result[threshold] = own
    except OSError as error:
        warn(f"{path} is unreadable ({first_line(error)}); the run is left out of slip_sizes")
        return None
    return result


# --- the sweep's structure -------------------------------------------------------------------


def strength_label(value: float) -> str:
    if math.isnan(value):
        return "?"
    if math.isinf(value):
        return "∞"
    return f"{value / 1e6:g} MPa"


def strength_order(value: float) -> tuple:
    # Ascending, inf (no breakage) last, unknown after it.
    return (math.isnan(value), value if not math.isnan(value) else 0.0)


def short_key(key: str, keys: list) -> str:
    """The last part of an axis key ("run.seed" -> "seed") unless another key ends the same."""
    last = key.rsplit(".", 1)[-1]
    return last if sum(k.rsplit(".", 1)[-1] == last for k in keys) == 1 else key


class Sweep:
    """The rows grouped by q_crit (categories) and by the other axes (conditions, repetitions)."""

    def __init__(self, rows: list, axis_keys: list):
        self.rows = rows
        values = sorted({r["critical_strength"] for r in rows}, key=strength_order)
        # NaN != NaN: keep a single unknown category.
        self.strengths = []
        for v in values:
            if not any((math.isnan(v) and math.isnan(s)) or v == s for s in self.strengths):
                self.strengths.append(v)
        self.labels = [strength_label(v) for v in self.strengths]
        others = [k for k in axis_keys if k != STRENGTH_AXIS]
        varying = [k for k in others if len({r["axes"].get(k, "") for r in rows}) > 1]
        self.repetition_keys = [k for k in varying if k.rsplit(".", 1)[-1].endswith("seed")]
        self.condition_keys = [k for k in varying if k not in self.repetition_keys]
        names = {k: short_key(k, varying) for k in varying}
        self.conditions = []
        self.condition_values = {}  # condition -> its axis values, one a line (tick labels)
        for r in rows:
            label = ", ".join(f"{names[k]}={r['axes'].get(k, '')}" for k in self.condition_keys)
            r["condition"] = label
            r["label"] = ", ".join(f"{names[k]}={r['axes'].get(k, '')}" for k in varying)
            if label not in self.conditions:
                self.conditions.append(label)
                self.condition_values[label] = "\n".join(r["axes"].get(k, "") for k in self.condition_keys)
        self.pooled = ""
        if len(self.conditions) > MAX_CONDITIONS:
            self.pooled = f"{len(self.conditions)} combinations of {', '.join(self.condition_keys)} pooled"
            for r in rows:
                r["condition"] = ""
            self.conditions = [""]
            self.condition_values = {"": ""}
            self.repetition_keys = varying
            self.condition_keys = []
        self.condition_names = ", ".join(names[k] for k in self.condition_keys)
        self.labels_other = sorted({r["label"] for r in rows}, key=[r["label"] for r in rows].index)

    def category(self, row: dict) -> int:
        v = row["critical_strength"]
        for k, s in enumerate(self.strengths):
            if (math.isnan(v) and math.isnan(s)) or v == s:
                return k
        raise ValueError(v)

    def cell(self, k: int, condition: str) -> list:
        return [r for r in self.rows if self.category(r) == k and r["condition"] == condition]

    def repeated(self) -> bool:
        """Whether some q_crit and condition has more than one run."""
        return any(len(self.cell(k, c)) > 1 for k in range(len(self.strengths)) for c in self.conditions)


# --- helpers ---------------------------------------------------------------------------------



def strength_axis(axis, sweep: Sweep, label: bool = True) -> None:
    """The categorical q_crit axis; a sweep of one or two values keeps its bars and points narrow."""
    axis.set_xticks(range(len(sweep.labels)))
    axis.set_xticklabels(sweep.labels)
    pad = 0.5 * max(0, 3 - len(sweep.labels))
    axis.set_xlim(-0.6 - pad, len(sweep.labels) - 0.4 + pad)
    if label:
        axis.set_xlabel(QCRIT_LABEL)


def finite(values) -> np.ndarray:
    values = np.asarray(values, dtype=float)
    return values[np.isfinite(values)]


def common(values, digits: int = 6):
    """The value all runs share (to `digits` significant digits), else None."""
    values = finite(values)
    if values.size == 0:
        return None
    rounded = {float(f"{v:.{digits}g}") for v in values}
    return values[0] if len(rounded) == 1 else None


def window_text(analyses: dict) -> str:
    start = common([a["window_start"] for a in analyses.values()], 3)
    end = common([a["window_end"] for a in analyses.values()], 3)
    if start is None or end is None:
        return "analysis window (shear time) differs between runs" if analyses else ""
    if end < 0.05:
        return f"analysis window {start * 1e3:g}–{end * 1e3:g} ms of shear"
    return f"analysis window {start:g}–{end:g} s of shear"


def threshold_text(value) -> str:
    return f"{value:g}" if value is not None else "threshold"


def title_lines(title: str, sweep: Sweep, manifest: dict, analyses: dict) -> str:
    states = {}
    for run in manifest.get("runs", []):
        state = run.get("state", "?") if isinstance(run, dict) else "?"
        states[state] = states.get(state, 0) + 1
    total = sum(states.values())
    parts = [f"{len(sweep.rows)} run{'s' if len(sweep.rows) != 1 else ''} in the table"]
    if total:
        parts[0] += f" of {total} in the sweep"
        unfinished = {s: n for s, n in states.items() if s != "done"}
        if unfinished:
            parts[0] += " (" + ", ".join(f"{n} {s}" for s, n in sorted(unfinished.items())) + ")"
    if sweep.repetition_keys:
        parts.append(f"repetitions over {', '.join(sweep.repetition_keys)}: mean and each run")
    if sweep.pooled:
        parts.append(sweep.pooled)
    window = window_text(analyses)
    if window:
        parts.append(window)
    return f"{title}\n" + "; ".join(parts)


def suptitle(figure, text: str) -> None:
    """The figure's title, its lines wrapped to the figure's width."""
    width = max(40, int(figure.get_figwidth() * 14))
    lines = [textwrap.fill(line, width) for line in text.splitlines()]
    figure.suptitle("\n".join(lines), fontsize=10)


def condition_colours(sweep: Sweep) -> dict:
    if len(sweep.conditions) == 1:
        return {sweep.conditions[0]: "tab:blue"}
    palette = plt.cm.tab10(np.arange(len(sweep.conditions)) % 10)
    return dict(zip(sweep.conditions, palette))


def strength_colours(sweep: Sweep) -> list:
    """Colours of the q_crit categories: dark to light with rising q_crit, inf black."""
    finite_count = sum(math.isfinite(v) for v in sweep.strengths)
    ramp = plt.cm.plasma(np.linspace(0.0, 0.8, max(finite_count, 1)))
    colours, k = [], 0
    for v in sweep.strengths:
        if math.isfinite(v):
            colours.append(ramp[k])
            k += 1
        else:
            colours.append((0.0, 0.0, 0.0, 1.0) if math.isinf(v) else (0.5, 0.5, 0.5, 1.0))
    return colours


def offsets(count: int, width: float) -> np.ndarray:
    """`count` positions spread over `width` around zero (all at zero for one)."""
    if count <= 1:
        return np.zeros(max(count, 0))
    return np.linspace(-width / 2, width / 2, count)


# --- figures ---------------------------------------------------------------------------------

QCRIT_LABEL = "critical strength $q_\\mathrm{crit}$ (∞: no breakage)"


def slip_counts(sweep: Sweep, analyses: dict, title: str):
    conditions = sweep.conditions
    n = len(conditions)
    figure, axis = plt.subplots(figsize=(max(6.5, 1.3 + len(sweep.strengths) * (1.1 + 0.7 * n)), 5.2))
    suptitle(figure, title)
    threshold = common([a["threshold"] for a in analyses.values()])
    axis.set_ylabel(f"number of slip events (Δμ > {threshold_text(threshold)})")
    group = 0.8 / n  # the width of one condition's pair of bars
    bar = group / 2
    top = 0.0
    repeated = sweep.repeated()
    texts = []
    condition_ticks = []
    for c, condition in enumerate(conditions):
        for k in range(len(sweep.strengths)):
            cell = sweep.cell(k, condition)
            if not cell:
                continue
            centre = k - 0.4 + group * (c + 0.5)
            condition_ticks.append((centre, sweep.condition_values[condition]))
            total = np.array([r["slips"] for r in cell])
            broken = np.array([r["slips_with_breakage"] for r in cell])
            for values, x, colour in ((total, centre - bar / 2, BLUE), (broken, centre + bar / 2, RED)):
                defined = finite(values)
                if defined.size == 0:
                    axis.text(x, 0, "no value", rotation=90, ha="center", va="bottom", fontsize=7, color="0.4")
                    continue
                axis.bar(x, defined.mean(), width=bar * 0.92, color=colour, edgecolor="black", linewidth=0.5,
                         zorder=2)
                top = max(top, defined.max())
                if repeated and defined.size > 1:
                    axis.plot(x + offsets(defined.size, bar * 0.5), defined, ls="none", marker="o", ms=4,
                              markerfacecolor="white", markeredgecolor="black", markeredgewidth=0.8, zorder=4)
            both = np.isfinite(total) & np.isfinite(broken)
            if both.any():
                slips, with_breakage = total[both].sum(), broken[both].sum()
                percent = f"{100.0 * with_breakage / slips:.0f}%" if slips > 0 else "–"
                texts.append((centre + bar / 2, broken[both].mean(), percent))
    if top <= 0:
        top = 1.0
        note(axis, "no slip events in any run's analysis window")
    axis.set_ylim(0, top * 1.18)
    narrow = n > 2
    for x, height, percent in texts:
        inside = height > (0.2 if narrow else 0.12) * top
        axis.text(x, height - 0.02 * top if inside else height + 0.015 * top, percent,
                  ha="center", va="top" if inside else "bottom", fontsize=8 if narrow else 9,
                  color="white" if inside else "darkred", fontweight="bold", rotation=90 if narrow else 0,
                  zorder=5, bbox={"boxstyle": "square,pad=0.1", "facecolor": RED if inside else "white",
                                  "edgecolor": "none", "alpha": 0.85})
    axis.yaxis.set_major_locator(ticker.MaxNLocator(integer=True))
    strength_axis(axis, sweep, label=False)
    second = None
    if n > 1:
        # The other axes' values under their bars, q_crit on a second row.
        axis.set_xticks([x for x, _ in condition_ticks])
        axis.set_xticklabels([label for _, label in condition_ticks], fontsize=8, rotation=90 if n > 3 else 0)
        axis.set_xlim(-0.5, len(sweep.strengths) - 0.5)  # grouped bars fill their categories
        for k in range(1, len(sweep.strengths)):
            axis.axvline(k - 0.5, color="0.8", lw=0.8, zorder=0)
        second = axis.secondary_xaxis("bottom")
        second.set_xticks(range(len(sweep.labels)))
        second.set_xticklabels(sweep.labels)
        second.tick_params(length=0)
        second.set_xlabel(f"{QCRIT_LABEL}; under the bars: {sweep.condition_names}")
    else:
        axis.set_xlabel(QCRIT_LABEL)
    axis.grid(alpha=0.3, axis="y", zorder=0)
    handles = [Patch(facecolor=BLUE, edgecolor="black", linewidth=0.5, label="all slip events"),
               Patch(facecolor=RED, edgecolor="black", linewidth=0.5,
                     label="slip events with grain breakage (% of all)")]
    if repeated:
        handles[0].set_label("all slip events (bar: mean over runs)")
        handles.append(Line2D([], [], ls="none", marker="o", ms=4, markerfacecolor="white",
                              markeredgecolor="black", label="each run"))
    axis.legend(handles=handles, fontsize=8, loc="best")
    if second is not None:
        # The q_crit row just below the tallest tick label of the other axes.
        second.spines["bottom"].set_visible(False)
        figure.tight_layout()
        renderer = figure.canvas.get_renderer()
        tallest = max((t.get_window_extent(renderer).height for t in axis.get_xticklabels() if t.get_text()),
                      default=0.0)
        second.spines["bottom"].set_position(("outward", tallest * 72.0 / figure.dpi + 8))
    figure.tight_layout()
    return figure


def slip_sizes(sweep: Sweep, analyses: dict, title: str):
    compact = len(sweep.rows) > 8  # a legend entry per run would hide the lines
    figure, panels = plt.subplots(1, 2, figsize=(12, 5.4 if not compact else 6.2))
    suptitle(figure, title)
    colours = strength_colours(sweep)
    others = sweep.labels_other
    ordered = sorted(sweep.rows, key=lambda r: (sweep.category(r), others.index(r["label"])))
    for axis, name, threshold_name, letter, what in (
            (panels[0], "slips", "threshold", "a", "slip events"),
            (panels[1], "major_slips", "major_threshold", "b", "major slip events")):
        threshold = common([a[threshold_name] for a in analyses.values()])
        axis.set_title(f"({letter}) {what}, friction drop Δμ > {threshold_text(threshold)}", fontsize=10)
        axis.set_xlabel("friction drop Δμ")
        axis.set_ylabel(f"{what} with drop ≥ Δμ")
        most, largest = 0, 0.0
        handles = []
        for i, row in enumerate(ordered):
            k = sweep.category(row)
            if compact:
                width, style = 1.0, sweep.conditions.index(row["condition"])
            else:
                # Lines drawn first are wider: equal counts of several runs stay visible.
                width = 1.2 + 1.3 * (1 - i / (len(ordered) - 1)) if len(ordered) > 1 else 1.4
                style = others.index(row["label"])
            label = sweep.labels[k] + (f", {row['label']}" if row["label"] else "")
            a = analyses.get(row["run"])
            line = dict(color=colours[k], ls=LINESTYLES[style % len(LINESTYLES)],
                        marker=MARKERS[style % len(MARKERS)])
            if a is None:
                handles.append(Line2D([], [], lw=width, ms=4, **line, label=f"{label}: no analysis.h5"))
                continue
            drops = a[name]
            start = a[threshold_name]
            if drops.size:
                count = np.arange(drops.size, 0, -1)  # N(>= drops[i])
                # From the threshold on: N(>= Δμ) is the whole count up to the smallest drop.
                x = np.concatenate([[start], drops]) if math.isfinite(start) and start < drops[0] else drops
                y = np.concatenate([[drops.size], count]) if x.size > drops.size else count
                axis.step(x, y, where="post", lw=width, color=line["color"], ls=line["ls"], alpha=0.9)
                axis.plot(drops, count, ls="none", marker=line["marker"], ms=3 if compact else 4.5,
                          color=line["color"], markeredgecolor="white", markeredgewidth=0.4)
                most = max(most, drops.size)
                largest = max(largest, drops[-1])
            handles.append(Line2D([], [], lw=width, ms=4.5, **line, label=f"{label}: {drops.size}"))
        if threshold is not None:
            axis.axvline(threshold, color="0.4", ls="--", lw=0.9)
            largest = max(largest, threshold)
        else:
            for a in analyses.values():
                if math.isfinite(a[threshold_name]):
                    axis.axvline(a[threshold_name], color="0.6", ls="--", lw=0.7)
                    largest = max(largest, a[threshold_name])
        axis.set_yscale("log")
        if most == 0:
            axis.set_ylim(0.8, 10)
            note(axis, f"no {what} in any run's analysis window" if analyses else "no run has an analysis.h5")
        else:
            axis.set_ylim(0.8, most * 1.6)
        plain_log_ticks(axis, "y")
        axis.yaxis.set_minor_formatter(ticker.NullFormatter())
        axis.set_xlim(0, largest * 1.08 if largest > 0 else 0.1)
        axis.grid(alpha=0.3, which="both")
        if not compact:
            axis.legend(handles=handles, fontsize=8, loc="upper right",
                        title="q_crit: number of events (dashed: threshold)", title_fontsize=8)
    if compact:
        # One legend for both panels: colour = q_crit, line style = the other axes.
        handles = []
        for k, label in enumerate(sweep.labels):
            runs = sum(sweep.category(r) == k for r in sweep.rows)
            handles.append(Line2D([], [], color=colours[k], lw=2.0, label=f"{label} ({runs} runs)"))
        if len(sweep.conditions) > 1:
            for c, condition in enumerate(sweep.conditions):
                handles.append(Line2D([], [], color="0.3", lw=1.0, ls=LINESTYLES[c % len(LINESTYLES)],
                                      marker=MARKERS[c % len(MARKERS)], ms=3, label=condition))
        handles.append(Line2D([], [], color="0.4", lw=0.9, ls="--", label="threshold"))
        missing = [r["run"] for r in sweep.rows if r["run"] not in analyses]
        if missing:
            handles.append(Line2D([], [], ls="none", label=f"{len(missing)} run(s) without analysis.h5"))
        columns = min(len(handles), 5)
        figure.legend(handles=handles, fontsize=8, loc="lower center", ncol=columns, frameon=False,
                      title="one line per run; colour: q_crit", title_fontsize=8)
        rows = -(-len(handles) // columns)
        figure.tight_layout(rect=(0, min(0.35, (0.2 * rows + 0.3) / figure.get_figheight()), 1, 1))
    else:
        figure.tight_layout()
    return figure


# Panels of versus_strength: column, title, y label, scale, error column, whether it starts at zero.
QUANTITIES = (
    ("friction_mean", "(a) mean friction in the window", "mean friction $\\mu = F_x/F_y$", 1.0, None, False),
    ("thickness_mean", "(b) mean layer thickness in the window", "mean layer thickness (mm)", 1e3, None, False),
    ("recurrence_mean", "(c) slip recurrence time, mean ± s.d.", "recurrence time of slip events (ms)", 1e3,
     "recurrence_deviation", True),
    ("mean_drop", "(d) mean friction drop of the slip events", "mean friction drop Δμ", 1.0, None, True),
    ("grains_broken", "(e) grains broken in the whole run", "grains broken", 1.0, None, True),
    ("fractal_dimension", "(f) fractal dimension, last snapshot", "fractal dimension D of N(≥ d) ∝ $d^{-D}$",
     1.0, None, False),
)


def versus_strength(sweep: Sweep, title: str):
    figure, grid = plt.subplots(2, 3, figsize=(14, 8.6))
    suptitle(figure, title)
    colours = condition_colours(sweep)
    n = len(sweep.conditions)
    spread = 0.5 / n  # the room of one condition's runs in a category
    repeated = sweep.repeated()
    for axis, (column, heading, label, scale, error, from_zero) in zip(grid.flat, QUANTITIES):
        axis.set_title(heading, fontsize=10)
        axis.set_ylabel(label)
        strength_axis(axis, sweep)
        axis.grid(alpha=0.3)
        empty = {}  # category -> x of the conditions without a value there
        missing_error = False
        anything = False
        largest = -math.inf
        for c, condition in enumerate(sweep.conditions):
            shift = (c - (n - 1) / 2) * spread if n > 1 else 0.0
            means = np.full(len(sweep.strengths), np.nan)
            for k in range(len(sweep.strengths)):
                cell = [r for r in sweep.cell(k, condition) if np.isfinite(r[column])]
                if not cell:
                    if sweep.cell(k, condition):
                        empty.setdefault(k, []).append(k + shift)
                    continue
                y = np.array([r[column] for r in cell]) * scale
                means[k] = y.mean()
                largest = max(largest, y.max())
                x = k + shift + offsets(len(cell), spread * 0.6 if len(cell) > 1 else 0.0)
                if error is not None:
                    e = np.array([r[error] for r in cell]) * scale
                    has = np.isfinite(e)
                    missing_error |= not has.all()
                    if has.any():
                        axis.errorbar(x[has], y[has], yerr=e[has], ls="none", color=colours[condition],
                                      capsize=3, lw=1.0, zorder=3)
                if len(cell) > 1:
                    axis.plot(x, y, ls="none", marker="o", ms=4, markerfacecolor="white",
                              markeredgecolor=colours[condition], markeredgewidth=1.0, zorder=4)
            defined = np.isfinite(means)
            if defined.any():
                anything = True
                xs = np.arange(len(means)) + shift
                axis.plot(xs[defined], means[defined], color=colours[condition], lw=1.0, alpha=0.6, zorder=2)
                axis.plot(xs[defined], means[defined], ls="none", marker=MARKERS[c % len(MARKERS)], ms=7,
                          color=colours[condition], markeredgecolor="black", markeredgewidth=0.5, zorder=5)
        if column == "thickness_mean":
            axis.ticklabel_format(axis="y", useOffset=False)
        if column == "grains_broken":
            axis.yaxis.set_major_locator(ticker.MaxNLocator(integer=True))
        if not anything:
            note(axis, "no value in any run")
            continue
        low, high = axis.get_ylim()
        if from_zero:
            # From zero, with a margin under it so that points at zero are whole.
            high = 1.0 if largest <= 0 else high
            low = -0.03 * high
            axis.set_ylim(low, high)
        for k, xs in empty.items():
            # One mark for the category when none of its conditions has a value.
            places = [k] if len(xs) == n else xs
            for x in places:
                axis.text(x, low + 0.03 * (high - low), "no value", rotation=90, ha="center", va="bottom",
                          fontsize=7, color="0.4")
        if error is not None and missing_error:
            axis.set_title(f"{heading}\n(no bar where a run's s.d. is undefined: too few slips)", fontsize=9)
    handles = []
    if n > 1:
        for c, condition in enumerate(sweep.conditions):
            handles.append(Line2D([], [], ls="-", lw=1.0, marker=MARKERS[c % len(MARKERS)], ms=7,
                                  color=colours[condition], markeredgecolor="black", markeredgewidth=0.5,
                                  label=condition))
    if repeated:
        handles += [Line2D([], [], ls="none", marker="o", ms=7, color="0.5", markeredgecolor="black",
                           markeredgewidth=0.5, label="mean over runs"),
                    Line2D([], [], ls="none", marker="o", ms=4, markerfacecolor="white",
                           markeredgecolor="0.3", label="each run")]
    if handles:
        figure.legend(handles=handles, fontsize=8, loc="lower center", ncol=min(len(handles), 6), frameon=False)
        figure.tight_layout(rect=(0, 0.04, 1, 1))
    else:
        figure.tight_layout()
    return figure


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("sweep_directory", type=pathlib.Path)
    arguments = parser.parse_args()
    directory = arguments.sweep_directory
    try:
        rows, axis_keys = read_table(directory / "aggregate.csv")
        manifest = read_manifest(directory / "manifest.json")
    except InputError as error:
        fail(str(error))
    if not rows:
        fail(f"{directory / 'aggregate.csv'} has no runs: no run of the sweep has finished")
    sweep = Sweep(rows, axis_keys)
    analyses = {}
    for row in rows:
        a = read_analysis(directory / "runs" / row["run"] / "analysis.h5")
        if a is not None:
            analyses[row["run"]] = a
    output = directory / "plots"
    try:
        output.mkdir(exist_ok=True)
    except OSError as error:
        fail(f"cannot create {output}: {first_line(error)}")
    name = directory.resolve().name
    save(slip_counts(sweep, analyses, title_lines(f"Slip events against q_crit — sweep {name}", sweep,
                                                  manifest, analyses)), output, "slip_counts")
    save(slip_sizes(sweep, analyses, title_lines(f"Slip sizes — sweep {name}", sweep, manifest, analyses)),
         output, "slip_sizes")
    save(versus_strength(sweep, title_lines(f"Friction, thickness, recurrence and breakage against q_crit — "
                                            f"sweep {name}", sweep, manifest, analyses)),
         output, "versus_strength")


if __name__ == "__main__":
    main()
