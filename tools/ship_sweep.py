#!/usr/bin/python3
"""Speed and thickness sweeps of a ship-ice scene against Lindqvist (1989); writes sweep.json and
sweep.png (mean ice load vs speed and vs thickness beside Lindqvist's curves).

    /usr/bin/python3 tools/ship_sweep.py --floe build/bin/floe --scene configs/ship_ice_small.yaml \\
        --speeds 2 3 4 5 6 7 --thicknesses 0.5 0.75 1.0 --duration 3 --out /tmp/sweep \\
        [--set output.fields=0 ...]

Each case is `floe run SCENE --set ...` (a one-step probe first reads the automatic dt, so that
every case simulates --duration seconds, or sails --distance metres: duration = distance /
speed, the same ice for every speed; without either the scene's own time section is used). Speed cases set modules.HULL.speed_knots. Thickness cases (at --thickness-speed knots)
move the sheet: bottom z_b = -rho_i/rho_w h, top z_b + h (the floating equilibrium about the
still-water level z = 0), in modules.PD.origin and in the z range of every list in --z-lists,
dx = h / --layers (the same number of particle layers for every thickness; the horizon follows
dx), and the hull's ice.thickness (Lindqvist's input, duplicated in the scene: docs/hull.md).
Lindqvist's numbers come from `floe lindqvist SCENE` with the same overrides.

The PD load reported: the time average of the resistance -Fx from the first contact to the end
of the run (steps without contact count as zero; from results.h5: keep output.interval small),
which is what Lindqvist's resistance is; also the scene's mean over contact steps
(mean_ice_resistance_N) and the maximum. Paper values (Liu, Xue & Lu 2023, Table 5 and section
5.3) are drawn for reference.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

import h5py
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PAPER_SPEED = {2: (2.370e6, 2.202e6), 3: (2.743e6, 3.921e6), 4: (3.120e6, 3.008e6), 5: (3.490e6, 4.612e6),
               6: (3.863e6, 4.307e6), 7: (4.237e6, 4.560e6)}  # kn: (Lindqvist row, PD-FEM)
PAPER_THICKNESS = {0.5: 0.978e6, 0.75: 1.569e6, 1.0: 3.921e6}  # m: PD-FEM mean, 3 kn


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"failed ({r.returncode}): {' '.join(cmd)}\n{r.stderr}")
    return r.stdout


def time_averaged(h5path, hull):
    with h5py.File(h5path, "r") as f:
        t = f["time"][:]
        fx = f[f"{hull}/ice_force_x_N"][:]
    contact = np.abs(fx) > 0
    if not contact.any():
        return 0.0, None
    i0 = int(np.argmax(contact))
    return float(-fx[i0:].mean()), float(t[i0])


def thickness_sets(a, h):
    rw_ri = a.ice_density / a.water_density
    zb = -rw_ri * h
    zt = zb + h
    pd = f"modules.{a.pd}"
    dx = h / a.layers
    s = [f"{pd}.dx={dx:.10g}", f"{pd}.origin.2={zb:.10g}", f"modules.{a.hull}.ice.thickness={h:.10g}"]
    for lst in a.z_lists:
        s += [f"{pd}.{lst}.min.2={zb:.10g}", f"{pd}.{lst}.max.2={zt:.10g}"]
    return s


def one_case(a, tag, sets):
    d = os.path.join(a.out, tag)
    base = [a.floe, "run", a.scene, "--quiet"]
    over = []
    for s in sets + a.set:
        over += ["--set", s]
    steps = []
    duration = a.duration
    if a.distance:
        # The same hull travel (the same ice) for every speed: duration = distance / speed.
        knots = [float(x.split("=")[1]) for x in sets if x.startswith(f"modules.{a.hull}.speed_knots=")][-1]
        duration = a.distance / (knots * 1852.0 / 3600.0)
    if duration:
        probe = os.path.join(a.out, tag + "_probe")
        run(base + ["--out", probe] + over + ["--set", "time.steps=1", "--set", "output.fields=0"])
        with open(os.path.join(probe, "summary.json")) as f:
            dt = json.load(f)["dt"]
        steps = ["--set", f"time.steps={math.ceil(duration / dt - 1e-9)}"]
    cmd = base + ["--out", d] + over + steps
    print(" ".join(cmd), flush=True)
    t0 = time.time()
    run(cmd)
    wall = time.time() - t0
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    ta, t_first = time_averaged(os.path.join(d, "results.h5"), a.hull)
    lq = json.loads(run([a.floe, "lindqvist", a.scene] + over))
    row = {"case": tag, "speed_knots": s["speed_m_per_s"] * 3600 / 1852, "ice_thickness_m": lq["ice_thickness_m"],
           "simulated_s": s["simulated_s"], "wall_s": wall, "first_contact_s": t_first,
           "time_averaged_resistance_N": ta, "mean_ice_resistance_N": s.get("mean_ice_resistance_N"),
           "max_ice_resistance_N": s.get("max_ice_resistance_N"), "ice_contact_time_s": s.get("ice_contact_time_s"),
           "lindqvist_total_N": lq["lindqvist_total_N"],
           "lindqvist_crushing_bending_N": lq["lindqvist_crushing_N"] + lq["lindqvist_bending_N"]}
    print(json.dumps(row), flush=True)
    return row


def lindqvist_curve(a, key_sets):
    out = []
    for sets in key_sets:
        over = []
        for s in sets + a.set:
            over += ["--set", s]
        lq = json.loads(run([a.floe, "lindqvist", a.scene] + over))
        out.append((lq["lindqvist_total_N"], lq["lindqvist_crushing_N"] + lq["lindqvist_bending_N"]))
    return np.array(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--floe", default="build/bin/floe")
    ap.add_argument("--scene", default="configs/ship_ice_small.yaml")
    ap.add_argument("--hull", default="hull", help="hull instance name")
    ap.add_argument("--pd", default="pd", help="PD instance name")
    ap.add_argument("--speeds", type=float, nargs="*", default=[2, 3, 4, 5, 6, 7])
    ap.add_argument("--thicknesses", type=float, nargs="*", default=[])
    ap.add_argument("--thickness-speed", type=float, default=3.0, help="knots, for the thickness sweep")
    ap.add_argument("--layers", type=int, default=2, help="particle layers through the thickness (dx = h / layers)")
    ap.add_argument("--z-lists", nargs="*", default=["regions.0", "boundary.0", "boundary.1", "boundary.2"],
                    help="PD lists of boxes whose z range is the sheet's")
    ap.add_argument("--ice-density", type=float, default=894.0)
    ap.add_argument("--water-density", type=float, default=1025.0)
    ap.add_argument("--duration", type=float, default=None, help="simulated seconds per case")
    ap.add_argument("--distance", type=float, default=None,
                    help="hull travel [m] per case instead: duration = distance / speed (the same ice at every speed)")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    t_start = time.time()
    speed_rows = [one_case(a, f"v{v:g}", [f"modules.{a.hull}.speed_knots={v:g}"]) for v in a.speeds]
    thick_rows = [one_case(a, f"h{h:g}", [f"modules.{a.hull}.speed_knots={a.thickness_speed:g}"] + thickness_sets(a, h))
                  for h in a.thicknesses]
    result = {"scene": a.scene, "duration_s": a.duration, "distance_m": a.distance, "sets": a.set, "wall_s": time.time() - t_start,
              "speed": speed_rows, "thickness": thick_rows}
    with open(os.path.join(a.out, "sweep.json"), "w") as f:
        json.dump(result, f, indent=1)

    panels = [p for p in (("speed", speed_rows), ("thickness", thick_rows)) if p[1]]
    fig, axes = plt.subplots(1, len(panels), figsize=(6 * len(panels), 4.2), squeeze=False)
    for ax, (kind, rows) in zip(axes[0], panels):
        if kind == "speed":
            x = [r["speed_knots"] for r in rows]
            xs = np.linspace(min(x + [2]), max(x + [7]), 11)
            curve = lindqvist_curve(a, [[f"modules.{a.hull}.speed_knots={v:g}"] for v in xs])
            px = sorted(PAPER_SPEED)
            ax.plot(px, [PAPER_SPEED[k][0] / 1e6 for k in px], "k^", mfc="none", label="paper: Lindqvist row")
            ax.plot(px, [PAPER_SPEED[k][1] / 1e6 for k in px], "kv", label="paper: PD-FEM")
            ax.set_xlabel("speed [kn]")
            title = "h = %g m" % rows[0]["ice_thickness_m"]
        else:
            x = [r["ice_thickness_m"] for r in rows]
            xs = np.linspace(min(x + [0.5]), max(x + [1.0]), 11)
            curve = lindqvist_curve(a, [[f"modules.{a.hull}.speed_knots={a.thickness_speed:g}",
                                         f"modules.{a.hull}.ice.thickness={h:.10g}"] for h in xs])
            px = sorted(PAPER_THICKNESS)
            ax.plot(px, [PAPER_THICKNESS[k] / 1e6 for k in px], "kv", label="paper: PD-FEM")
            ax.set_xlabel("ice thickness [m]")
            title = "%g kn, %d layers (dx = h/%d)" % (a.thickness_speed, a.layers, a.layers)
        ax.plot(xs, curve[:, 0] / 1e6, "-", color="C3", label="Lindqvist total")
        ax.plot(xs, curve[:, 1] / 1e6, "--", color="C3", label="Lindqvist crushing + bending")
        ax.plot(x, [r["time_averaged_resistance_N"] / 1e6 for r in rows], "o-", color="C0",
                label="floe PD: time average from first contact")
        ax.plot(x, [(r["mean_ice_resistance_N"] or 0) / 1e6 for r in rows], "o:", color="C0", mfc="none",
                label="floe PD: mean over contact steps")
        ax.set_ylabel("ice resistance [MN]")
        span = f"{a.distance:g} m sailed" if a.distance else f"{rows[0]['simulated_s']:.2g} s simulated"
        ax.set_title(f"{os.path.basename(a.scene)}, {title}, {span}", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    png = os.path.join(a.out, "sweep.png")
    fig.savefig(png, dpi=120)
    print(png)
    print(f"total wall {time.time() - t_start:.0f} s")


if __name__ == "__main__":
    main()
