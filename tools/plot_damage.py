#!/usr/bin/python3
"""Damage picture of a PD run: reads the module's field file (DIR/<name>_fields.h5, located
through DIR/<name>.xdmf) and writes a PNG of the damage field (eq. 5) at the last output.

    /usr/bin/python3 tools/plot_damage.py OUT_DIR [--name pd] [--out damage.png] [--deformed SCALE]

Uses Debian's python3-numpy, python3-h5py, python3-matplotlib.
"""
import argparse
import os
import sys

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from floe_xdmf import grids  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--name", default="pd")
    ap.add_argument("--out", default=None)
    ap.add_argument("--deformed", type=float, default=0.0, help="displacement magnification (0: reference)")
    a = ap.parse_args()
    xdmf = os.path.join(a.dir, f"{a.name}.xdmf")
    h5 = os.path.join(a.dir, f"{a.name}_fields.h5")
    time, attrs = grids(xdmf)[-1]
    geometry = attrs["geometry"]
    if "damage" not in attrs:
        sys.exit(f"{xdmf}: no damage field")
    with h5py.File(h5, "r") as f:
        x = np.asarray(f[geometry]).reshape(-1, 3)
        d = np.asarray(f[attrs["damage"]]).reshape(-1)
        if a.deformed and "displacement" in attrs:
            x = x + a.deformed * np.asarray(f[attrs["displacement"]]).reshape(-1, 3)
    fig, ax = plt.subplots(figsize=(6.4, 6.0), dpi=150)
    span = max(np.ptp(x[:, 0]), np.ptp(x[:, 1]))
    # Particles sit on a lattice: draw them as an image (one pixel per lattice site, the
    # maximum over z in 3D), empty sites transparent.
    xs, ix = np.unique(np.round(x[:, 0], 12), return_inverse=True)
    ys, iy = np.unique(np.round(x[:, 1], 12), return_inverse=True)
    img = np.full((len(ys), len(xs)), np.nan)
    np.fmax.at(img, (iy, ix), d)
    h = 0.5 * (xs[1] - xs[0]) if len(xs) > 1 else 1e-3
    sc = ax.imshow(img, origin="lower", cmap="jet", vmin=0, vmax=max(0.5, float(d.max())), interpolation="nearest",
                   extent=[(xs[0] - h) * 1e3, (xs[-1] + h) * 1e3, (ys[0] - h) * 1e3, (ys[-1] + h) * 1e3])
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(f"{a.name}: damage at t = {time:.3e} s ({len(d)} particles, {span * 1e3:.1f} mm)")
    fig.colorbar(sc, ax=ax, label="damage φ (eq. 5)")
    out = a.out or os.path.join(a.dir, f"{a.name}_damage.png")
    fig.tight_layout()
    fig.savefig(out)
    print(out)


if __name__ == "__main__":
    main()
