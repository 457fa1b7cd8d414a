#!/usr/bin/python3
"""Ice-breaking sequence of a ship scene, as in the paper's Fig. 11 (a-h): the PD particles seen
from above at their current positions, coloured by damage (eq. 5), at several field outputs, with
the hull's waterline (its triangles cut by the plane z = WATERLINE) drawn over them.

    /usr/bin/python3 tools/plot_icebreaking.py OUT_DIR [--panels 8] [--times T ...]
                                               [--waterline 0] [--out icebreaking.png] [--dpi 110]

Reads DIR/pd.xdmf + pd_fields.h5 and DIR/hull.xdmf + hull_fields.h5 (field outputs: the scene's
output.fields). Particles that sank below the sheet (z < bottom - 0.5 m) are drawn grey: broken
ice pushed under. Uses Debian's python3-numpy, python3-h5py, python3-matplotlib.
"""
import argparse
import os

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from floe_xdmf import grids  # noqa: E402


def waterline_segments(points, cells, z0):
    """Segments (x0, y0, x1, y1) where the triangles cross the plane z = z0."""
    segs = []
    for tri in cells:
        p = points[tri]
        s = p[:, 2] - z0
        cross = []
        for a, b in ((0, 1), (1, 2), (2, 0)):
            if (s[a] < 0) != (s[b] < 0):
                w = s[a] / (s[a] - s[b])
                cross.append(p[a] + w * (p[b] - p[a]))
        if len(cross) == 2:
            segs.append((cross[0][0], cross[0][1], cross[1][0], cross[1][1]))
    return segs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--panels", type=int, default=8)
    ap.add_argument("--times", type=float, nargs="*", help="output times to show (nearest output each)")
    ap.add_argument("--waterline", type=float, default=0.0, help="z of the still-water level [m]")
    ap.add_argument("--out", default=None)
    ap.add_argument("--dpi", type=int, default=110)
    a = ap.parse_args()
    pd_grids = grids(os.path.join(a.dir, "pd.xdmf"))
    hull_path = os.path.join(a.dir, "hull.xdmf")
    hull_grids = grids(hull_path) if os.path.exists(hull_path) else []
    times = np.array([t for t, _ in pd_grids])
    if a.times:
        picks = sorted({int(np.argmin(np.abs(times - t))) for t in a.times})
    else:
        n = max(1, min(a.panels, len(pd_grids) - 1))
        picks = sorted({int(round(i)) for i in np.linspace(1, len(pd_grids) - 1, n)})
    cols = min(4, len(picks))
    rows = (len(picks) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.9 * rows), squeeze=False)
    with h5py.File(os.path.join(a.dir, "pd_fields.h5"), "r") as f:
        X = f[pd_grids[0][1]["geometry"]][()]
        zbottom = X[:, 2].min()
        lo, hi = X.min(axis=0), X.max(axis=0)
        hf = h5py.File(os.path.join(a.dir, "hull_fields.h5"), "r") if hull_grids else None
        sc = None
        for k, gi in enumerate(picks):
            ax = axes[k // cols][k % cols]
            t, d = pd_grids[gi]
            u = f[d["displacement"]][()]
            dmg = f[d["damage"]][()]
            y = X + u
            sunk = y[:, 2] < zbottom - 0.5
            order = np.argsort(y[:, 2])  # the top layer drawn last
            order = order[~sunk[order]]
            ax.scatter(y[sunk, 0], y[sunk, 1], s=2, c="0.7", linewidths=0)
            sc = ax.scatter(y[order, 0], y[order, 1], s=3, c=dmg[order], cmap="jet", vmin=0, vmax=1, linewidths=0)
            if hf is not None:
                hi_ = min(range(len(hull_grids)), key=lambda i: abs(hull_grids[i][0] - t))
                hd = hull_grids[hi_][1]
                pts = hf[hd["geometry"]][()]
                cells = hf[hd["topology"]][()] if hd.get("topology") else None
                if cells is not None:
                    for x0, y0, x1, y1 in waterline_segments(pts, cells.reshape(-1, 3), a.waterline):
                        ax.plot([x0, x1], [y0, y1], "k-", lw=0.8)
            ax.set_xlim(lo[0] - 2, hi[0] + 1)
            ax.set_ylim(lo[1] - 1, hi[1] + 1)
            ax.set_aspect("equal")
            ax.set_title(f"({chr(ord('a') + k)}) t = {t:.2f} s", fontsize=9)
            ax.tick_params(labelsize=7)
        for k in range(len(picks), rows * cols):
            axes[k // cols][k % cols].axis("off")
        if hf is not None:
            hf.close()
    fig.colorbar(sc, ax=axes.ravel().tolist(), shrink=0.8, label="damage (eq. 5); grey: pushed under")
    fig.suptitle(f"{os.path.basename(os.path.abspath(a.dir))}: ice seen from above (x, y [m]), hull waterline in black",
                 fontsize=10)
    out = a.out or os.path.join(a.dir, "icebreaking.png")
    fig.savefig(out, dpi=a.dpi, bbox_inches="tight")
    print(out)


if __name__ == "__main__":
    main()
