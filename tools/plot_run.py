#!/usr/bin/env python3
"""Plots of a gouge run's series: RUN_DIR/run.png.

    tools/plot_run.py RUN_DIR [--output FILE]

Four panels against the bottom plate's shear displacement (mm): macroscopic
friction mu = F_x / F_y on the top plate, layer thickness (plate centre to
centre), normal stress on the top plate, and the energy budget since shearing
began (work of the plates, and where it went: kinetic + elastic, damping,
frictional sliding, grain breakage). The preparation (compaction, settling) is left out.
Reads run.h5 with h5py; the layout is in runtime/RUN.md.
"""
import argparse
import pathlib
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

SHEARING = 2


def read_series(run_directory: pathlib.Path) -> dict:
    path = run_directory / "run.h5"
    if not path.exists():
        sys.exit(f"plot_run: {path} does not exist; give the directory a gouge run wrote")
    with h5py.File(path, "r") as run:
        return {name: np.asarray(values) for name, values in run["series"].items()}


def plot(series: dict, output: pathlib.Path, title: str) -> None:
    shear = series["phase"] >= SHEARING
    if shear.sum() < 2:
        sys.exit("plot_run: the run has fewer than two series rows while shearing")
    s = {name: values[shear] for name, values in series.items()}
    displacement = s["shear_displacement"] * 1e3  # mm
    figure, axes = plt.subplots(4, 1, figsize=(8, 11), sharex=True)
    axes[0].plot(displacement, s["friction"], lw=0.8)
    axes[0].set_ylabel("friction $\\mu = F_x/F_y$")
    axes[1].plot(displacement, s["thickness"] * 1e3, lw=0.8, color="tab:green")
    axes[1].set_ylabel("thickness (mm)")
    axes[2].plot(displacement, s["normal_stress"] * 1e-6, lw=0.8, color="tab:red")
    axes[2].set_ylabel("normal stress (MPa)")
    axes[2].ticklabel_format(axis="y", useOffset=False)
    start = {name: values[0] for name, values in s.items()}
    change = {name: s[name] - start[name] for name in s}
    work = change["plate_work"]
    stored = change["kinetic_energy"] + change["elastic_energy"]
    damping = change["normal_damping_dissipation"] + change["tangential_damping_dissipation"]
    axes[3].plot(displacement, work * 1e3, color="black", label="work of the plates")
    breakage = change.get("breakage_dissipation", np.zeros_like(work))
    axes[3].stackplot(
        displacement,
        change["friction_dissipation"] * 1e3,
        damping * 1e3,
        breakage * 1e3,
        stored * 1e3,
        labels=["frictional sliding", "damping", "breakage", "kinetic + elastic"],
        alpha=0.6,
    )
    axes[3].set_ylabel("energy since shear began (mJ)")
    axes[3].legend(loc="upper left", fontsize=8)
    axes[3].set_xlabel("shear displacement of the bottom plate (mm)")
    for axis in axes:
        axis.grid(alpha=0.3)
    axes[0].set_title(title)
    figure.tight_layout()
    figure.savefig(output, dpi=120)
    print(f"plot_run: wrote {output}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_directory", type=pathlib.Path)
    parser.add_argument("--output", type=pathlib.Path, help="image file (default RUN_DIR/run.png)")
    arguments = parser.parse_args()
    output = arguments.output or arguments.run_directory / "run.png"
    plot(read_series(arguments.run_directory), output, str(arguments.run_directory))


if __name__ == "__main__":
    main()
