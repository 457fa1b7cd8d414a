#!/usr/bin/python3
"""Ice-load time history of a ship-ice run: reads OUT_DIR/results.h5 (the hull's per-step scalars
ice_force_{x,y,z}_N and, when present, PD's contact_force_x_N) and writes a PNG.

    /usr/bin/python3 tools/plot_ice_load.py OUT_DIR [--hull hull] [--out OUT_DIR/ice_load.png] [--watch S]

--watch S: a running run; redraws the PNG every S seconds from the rows written so far (floe keeps
OUT_DIR/results.h5 a complete file of the rows up to a recent flush while it runs) until the run ends
(OUT_DIR/summary.json appears), then draws the final one and exits.

Fx is the force of the ice on the hull along x (negative = resistance against the motion in +x).
Also prints mean / max / std of -Fx over the records with contact, and the time average of -Fx
from the first contact to the end (time_averaged_resistance_N). With OUT_DIR/summary.json from a
scene whose hull reports the full-engagement window (steady_window_s, steady_ice_resistance_N),
the window is shaded and its resistance drawn beside Lindqvist's crushing + bending (static and
with its speed factor), Lindqvist's total and Riska's; where the window never opened (the whole
bow breadth never entered the ice) the plot says so: such a load is not comparable with Lindqvist.
Uses python3-numpy, -h5py, -matplotlib.
"""
import argparse
import json
import os
import sys
import time

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def find(f, name):
    """The dataset whose path ends with `name` (e.g. hull/ice_force_x_N), or None."""
    hits = []
    f.visititems(lambda p, o: hits.append(p) if isinstance(o, h5py.Dataset) and p.endswith(name) else None)
    return f[hits[0]][:] if hits else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--hull", default="hull", help="hull instance name")
    ap.add_argument("--out", default=None)
    ap.add_argument("--watch", type=float, default=None, metavar="S",
                    help="redraw every S seconds until OUT_DIR/summary.json appears")
    a = ap.parse_args()
    if a.watch is None:
        draw(a)
        return
    if not a.watch > 0:
        sys.exit("--watch S: S must be a positive number of seconds")
    spath = os.path.join(a.dir, "summary.json")
    while True:
        done = os.path.exists(spath)  # looked at before reading: the last draw has every row
        try:
            draw(a)
        except (OSError, KeyError) as e:  # results.h5 not there yet (before the first flush), or replaced
            print(f"waiting for {os.path.join(a.dir, 'results.h5')}: {e}", file=sys.stderr)
            if done:
                raise
        sys.stdout.flush()
        if done:
            return
        time.sleep(a.watch)


def draw(a):
    plt.close("all")
    path = os.path.join(a.dir, "results.h5")
    with h5py.File(path, "r") as f:
        t = f["time"][:]
        comps = {c: find(f, f"{a.hull}/ice_force_{c}_N") for c in "xyz"}
        if comps["x"] is None:
            comps = {c: find(f, f"ice_force_{c}_N") for c in "xyz"}
        if comps["x"] is None:
            sys.exit(f"{path}: no ice_force_x_N scalar (is there a hull module?)")
        hx = find(f, "hull_x_m")
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for c, style in zip("xyz", ("-", "--", ":")):
        if comps[c] is not None:
            ax.plot(t, comps[c] / 1e3, style, lw=0.8, label=f"F{c}")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("ice force on the hull [kN]")
    fx = comps["x"]
    contact = np.abs(fx) > 0
    title = os.path.basename(os.path.abspath(a.dir))
    if contact.any():
        r = -fx[contact]
        title += f": resistance -Fx mean {r.mean()/1e3:.1f} kN, max {r.max()/1e3:.1f} kN, std {r.std()/1e3:.1f} kN"
        # Time average over the interaction (first contact to the end, steps without contact
        # count as zero): the paper's "average ice force during the period of ship-ice
        # interaction", the quantity to set beside Lindqvist's resistance.
        i0 = int(np.argmax(contact))
        ta = float(-fx[i0:].mean())
        title += f"; time-averaged from first contact {ta/1e3:.1f} kN"
        print(json.dumps({"records": int(len(fx)), "records_with_contact": int(contact.sum()),
                          "first_contact_s": float(t[i0]),
                          "mean_resistance_N": float(r.mean()),
                          "max_resistance_N": float(r.max()), "std_resistance_N": float(r.std()),
                          "time_averaged_resistance_N": ta}))
    summary = {}
    spath = os.path.join(a.dir, "summary.json")
    if os.path.exists(spath):
        with open(spath) as sf:
            summary = json.load(sf)
    if "steady_window_s" in summary:
        window = summary["steady_window_s"]
        if window is None or summary.get("steady_ice_resistance_N") is None:
            ax.text(0.01, 0.97, "partial engagement: the whole bow breadth never entered the ice;\n"
                    "not comparable with Lindqvist (see configs/ship_ice_validation.yaml)",
                    transform=ax.transAxes, va="top", fontsize=8, color="darkred",
                    bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "darkred"})
        else:
            steady = summary["steady_ice_resistance_N"]
            ax.axvspan(window[0], window[1], color="tab:green", alpha=0.08, label="full engagement")
            ax.hlines(-steady / 1e3, window[0], window[1], colors="tab:green", lw=2,
                      label=f"steady resistance {steady/1e6:.2f} MN (as -Fx)")
            refs = []
            if "lindqvist_crushing_N" in summary and "lindqvist_bending_N" in summary:
                cb = summary["lindqvist_crushing_N"] + summary["lindqvist_bending_N"]
                v, h = summary.get("speed_m_per_s"), summary.get("ice_thickness_m")
                refs.append((cb, "Lindqvist crushing + bending", "tab:red", "--"))
                if v is not None and h:
                    refs.append((cb / (1 + 1.4 * v / np.sqrt(9.81 * h)), "the same, static", "tab:red", ":"))
            if "lindqvist_total_N" in summary:
                refs.append((summary["lindqvist_total_N"], "Lindqvist total", "tab:purple", "--"))
            if summary.get("riska_total_N") is not None:
                refs.append((summary["riska_total_N"], "Riska et al. 1997", "tab:brown", "--"))
            for value, label, colour, style in refs:
                ax.axhline(-value / 1e3, color=colour, ls=style, lw=1, label=f"{label} {value/1e6:.2f} MN (as -Fx)")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    if hx is not None:
        top = ax.secondary_xaxis("top", functions=(lambda x: np.interp(x, t, hx), lambda y: np.interp(y, hx, t)))
        top.set_xlabel("stem position x [m]")
    out = a.out or os.path.join(a.dir, "ice_load.png")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main()
