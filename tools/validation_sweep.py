#!/usr/bin/python3
"""The speed sweep on the validation scene (issue 12, item 5): steady_ice_resistance_N against
speed, beside Lindqvist (1989) and Riska et al. (1997), as in the paper's Fig. 14.

Run the cases (one `floe run` each; hours: docs/ship.md gives the wall times):

    /usr/bin/python3 tools/validation_sweep.py run --speeds 2 7 --out /tmp/vsweep [--floe build/bin/floe] \\
        [--parallel 2]

--parallel N runs N cases at once, each on its own core with one PD thread (on this 2-core
machine the validation scene runs about as fast on one thread as on two: docs/ship.md).

Thickness (run --thickness H at one speed; the exponent against Lindqvist's):

    /usr/bin/python3 tools/validation_sweep.py run --speeds 3 --thickness 0.75 --out /tmp/vsweep
    /usr/bin/python3 tools/validation_sweep.py thickness /tmp/vsweep/v3_h0.75 /tmp/validation --out /tmp/vsweep
    (--previous docs/ship/validation_thickness.json keeps the recorded rows of thicknesses not given)

Plot finished runs (any run directories of configs/ship_ice_validation.yaml, e.g. the shipped
scene's at 3 kn; --pair REF RUN adds the run-to-run scatter of two runs at one speed):

    /usr/bin/python3 tools/validation_sweep.py plot /tmp/vsweep/v2 /tmp/v /tmp/vsweep/v7 \\
        --pair /tmp/v /tmp/v_shift --out /tmp/vsweep

Each case is the validation scene at `modules.hull.speed_knots = v`, sailing until the whole
bow breadth has been in the ice for `--window` s (default 10.3): the widest waterline section
(bow_length aft of the stem, the stem starting 0.6 m before the ice edge) passes x = 0 at
(bow_length + 0.6) / v. The ice is lengthened in x where the stem would come closer than 11 m
to the PD region's end (as in the scene at 3 kn: stem at 45.5 m, PD to 56 m), with the FEM's
fixed x face 44 m beyond it, as in the scene (>= 3 l_c from the stem). Everything else is the
scene's. Lindqvist's and Riska's values come from `floe lindqvist` at the same speed.

The plot: floe's steady resistance (mean over the full-engagement window); its error bar is the
run-to-run scatter where a --pair is given at that speed, else the spread (min to max) of the
2-s window means inside the steady window, drawn thinner. Lindqvist's crushing + bending with
its speed factor (the reference issue 12 names), without it (static), his total, and Riska's
total. Writes DIR/validation_speed.json, DIR/validation_speed.png and a Markdown table on stdout.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.ticker  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "configs", "ship_ice_validation.yaml")
KNOT = 1852.0 / 3600.0     # m/s
BOW_LENGTH = 29.6          # m, Table 2 (the scene's modules.hull.bow.length)
START = 0.6                # m, the stem's start before the ice edge (modules.hull.start_position)
PD_END = 56.0              # m, the scene's PD region end in x
STEM_MARGIN = 11.0         # m, the scene's margin from the stem's last position to PD_END
FEM_BEYOND = 44.0          # m, the scene's FEM beyond the PD region in x (to the fixed face)
HALF_WIDTH = 20.0          # m, the PD region's |y|
Z0, Z1 = -0.8722, 0.1278   # the sheet's z range


def sh(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"failed ({r.returncode}): {' '.join(cmd)}\n{r.stderr}")
    return r.stdout


RHO_I, RHO_W, G = 894.0, 1025.0, 9.81   # the scene's ice and water densities, gravity


def thickness_sets(h):
    """--set overrides that give the validation scene ice of thickness h (m) instead of 1 m, at
    the same resolution through the thickness (2 PD layers: dx = h/2, horizon 3 dx) and floating
    at its draft rho_i/rho_w h; the FEM's buoyancy tractions scale with h as in eq. 19-21 (the
    scene's 5027.625 and 3742.515 Pa at 1 m), its Winkler stiffness rho_w g does not."""
    if h == 1.0:
        return []
    z0 = -RHO_I / RHO_W * h
    z1 = z0 + h
    return [
        f"modules.pd.dx={h / 2:g}",
        f"modules.pd.origin=[0.0, 0.0, {z0:.6g}]",
        f"modules.fem.tractions=[{{face: zmin, value: [0, 0, {RHO_W * G * h / 2:.10g}]}}, "
        f"{{face: zmax, value: [0, 0, {(RHO_I - RHO_W / 2) * G * h:.10g}]}}]",
        f"modules.hull.ice.thickness={h:g}",
    ]


def case_sets(v_kn, dt, window, h=1.0):
    """--set overrides of the validation scene at v_kn knots in ice h m thick."""
    v = v_kn * KNOT
    duration = (BOW_LENGTH + START) / v + window
    steps = math.ceil(duration / dt)
    stem_end = duration * v - START
    pd_end = max(PD_END, 2.0 * math.ceil((stem_end + STEM_MARGIN) / 2.0))  # FEM elements are 2 m
    sets = [f"modules.hull.speed_knots={v_kn:g}", f"time.steps={steps}", f"output.fields={max(1, steps // 10)}"]
    if pd_end > PD_END or h != 1.0:
        z0, z1 = (Z0, Z1) if h == 1.0 else (-RHO_I / RHO_W * h, h - RHO_I / RHO_W * h)
        zlo, zhi = (-1.0, 0.2) if h == 1.0 else (z0 - 0.1, z1 + 0.1)
        L = pd_end + FEM_BEYOND
        n = int(round(L / 2.0))
        sets += [
            "modules.fem.mesh.boxes=["
            f"{{origin: [0.0, -60.0, {z0:.6g}], size: [{L:g}, 40.0, {h:g}], divisions: [{n}, 20, 1]}}, "
            f"{{origin: [0.0, 20.0, {z0:.6g}], size: [{L:g}, 40.0, {h:g}], divisions: [{n}, 20, 1]}}, "
            f"{{origin: [{pd_end:g}, -20.0, {z0:.6g}], size: [{FEM_BEYOND:g}, 40.0, {h:g}], divisions: [22, 20, 1]}}]",
            f"modules.fem.interface={{box: {{min: [-0.01, -22.01, {zlo:.6g}], max: [{pd_end + 2.01:g}, 22.01, {zhi:.6g}]}}}}",
            f"modules.pd.regions=[{{min: [0.0, -{HALF_WIDTH:g}, {z0:.6g}], max: [{pd_end:g}, {HALF_WIDTH:g}, {z1:.6g}]}}]",
            "modules.pd.embedded=["
            f"{{min: [{pd_end:g}, -21.5, {z0:.6g}], max: [{pd_end + 1.5:g}, 21.5, {z1:.6g}]}}, "
            f"{{min: [0.0, -21.5, {z0:.6g}], max: [{pd_end:g}, -20.0, {z1:.6g}]}}, "
            f"{{min: [0.0, 20.0, {z0:.6g}], max: [{pd_end:g}, 21.5, {z1:.6g}]}}]",
        ]
    return sets + thickness_sets(h)


def auto_dt(floe, h=1.0):
    """The scene's automatic dt, exactly (a one-step run; `floe check` prints it rounded)."""
    with tempfile.TemporaryDirectory(prefix="floe-validation-sweep-") as tmp:
        probe = os.path.join(tmp, "probe")
        cmd = [floe, "run", SCENE, "--out", probe, "--quiet", "--set", "time.steps=1", "--set", "output.fields=0"]
        for s in case_sets(3.0, 1.0, 0.0, h)[3:]:
            cmd += ["--set", s]
        sh(cmd)
        with open(os.path.join(probe, "summary.json")) as f:
            return json.load(f)["dt"]


def cmd_run(a):
    dt = auto_dt(a.floe, a.thickness)
    os.makedirs(a.out, exist_ok=True)
    cases = []
    for v in a.speeds:
        d = os.path.join(a.out, f"v{v:g}" + ("" if a.thickness == 1.0 else f"_h{a.thickness:g}"))
        cmd = [a.floe, "run", SCENE, "--out", d, "--quiet", "--checkpoint-every", "20000"]
        extra = list(a.set)
        if a.parallel > 1:
            # One PD thread per case, each case on its own core: the cases are bitwise those of
            # any thread count, and the validation scene gains little from a second thread.
            extra.append("modules.pd.threads=1")
        for s in case_sets(v, dt, a.window, a.thickness) + extra:
            cmd += ["--set", s]
        print(" ".join(f"'{c}'" if " " in c else c for c in cmd), flush=True)
        cases.append((v, d, cmd))
    if a.dry_run:
        return
    running = []  # (v, d, process, core)
    failed = []

    def reap(block):
        for item in list(running):
            v, d, proc, core = item
            if proc.poll() is None and not block:
                continue
            proc.wait()
            running.remove(item)
            if proc.returncode != 0:
                failed.append(f"{v:g} kn (exit {proc.returncode}; see {d}/floe.log)")
                continue
            with open(os.path.join(d, "summary.json")) as f:
                s = json.load(f)
            print(f"{v:g} kn: steady_ice_resistance_N {s['steady_ice_resistance_N']:.6g}, wall {s['wall_s']:.0f} s",
                  flush=True)
            return core
        return None

    free = list(range(a.parallel))
    for v, d, cmd in cases:
        while not free:
            core = reap(block=False)
            if core is None:
                time.sleep(2)
            else:
                free.append(core)
        core = free.pop(0)
        os.makedirs(d, exist_ok=True)
        log = open(os.path.join(d, "floe.log"), "w")
        pinned = ["taskset", "-c", str(core % os.cpu_count())] + cmd if a.parallel > 1 else cmd
        running.append((v, d, subprocess.Popen(pinned, stdout=log, stderr=subprocess.STDOUT), core))
    while running:
        reap(block=True)
    if failed:
        sys.exit("failed: " + ", ".join(failed))


def window_means(d, s, width=2.0):
    with h5py.File(os.path.join(d, "results.h5"), "r") as f:
        t = f["time"][:]
        r = -f["hull/ice_force_x_N"][:]
    t0, t1 = s["steady_window_s"]
    out = []
    a = t0
    while a + width <= t1 + 1e-9:
        m = (t >= a) & (t < a + width)
        if m.any():
            out.append(float(r[m].mean()))
        a += width
    return out


def max_speed(d, s):
    """The fastest particle over the steady window [m/s] (results.h5 pd/max_speed_m_per_s, on the
    recorded steps), None for a run made before that scalar existed. A few particles flying far
    faster than the hull (3 kn is 1.54 m/s) show energy the global balance guard does not see."""
    with h5py.File(os.path.join(d, "results.h5"), "r") as f:
        if "pd/max_speed_m_per_s" not in f:
            return None
        t = f["time"][:]
        v = f["pd/max_speed_m_per_s"][:]
    t0, t1 = s["steady_window_s"]
    m = (t >= t0) & (t <= t1)
    return float(v[m].max()) if m.any() else None


def window_span(wm):
    """The 2-s window means' range as table text, in MN."""
    return f"{min(wm) / 1e6:.2f}-{max(wm) / 1e6:.2f}" if wm else "-"


def save_figure(fig, ax, path, which="major"):
    ax.grid(alpha=0.3, which=which)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def lindqvist(floe, v_kn):
    return json.loads(sh([floe, "lindqvist", SCENE, "--set", f"modules.hull.speed_knots={v_kn:g}"]))


def cmd_plot(a):
    rows = []
    pairs = {}
    for ref, run in a.pair or []:
        with open(os.path.join(ref, "summary.json")) as f:
            r1 = json.load(f)
        with open(os.path.join(run, "summary.json")) as f:
            r2 = json.load(f)
        v = round(r1["speed_m_per_s"] / KNOT, 6)
        pairs[v] = (r1["steady_ice_resistance_N"], r2["steady_ice_resistance_N"], os.path.abspath(run))
    for d in a.dirs:
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
        if s.get("scene") != "ship_ice_validation":
            sys.exit(f"{d}: scene {s.get('scene')!r}, not ship_ice_validation")
        v = round(s["speed_m_per_s"] / KNOT, 6)
        lq = lindqvist(a.floe, v)
        cb = lq["lindqvist_crushing_N"] + lq["lindqvist_bending_N"]
        fn = s["speed_m_per_s"] / math.sqrt(9.81 * lq["ice_thickness_m"])
        wm = window_means(d, s)
        R = s["steady_ice_resistance_N"]
        row = {"dir": os.path.abspath(d), "speed_knots": v, "steady_ice_resistance_N": R,
               "steady_ice_resistance_std_N": s["steady_ice_resistance_std_N"], "steady_window_s": s["steady_window_s"],
               "window_means_2s_N": wm, "wall_s": s["wall_s"], "steps": s["steps"], "particles": s.get("particles"),
               "broken_bonds": s.get("broken_bonds"), "floe_count": s.get("floe_count"),
               "max_particle_speed_m_per_s": max_speed(d, s),
               "lindqvist_crushing_bending_N": cb, "lindqvist_crushing_bending_static_N": cb / (1 + 1.4 * fn),
               "lindqvist_total_N": lq["lindqvist_total_N"], "riska_total_N": lq["riska_total_N"],
               "error_vs_crushing_bending": R / cb - 1}
        if v in pairs:
            p = pairs[v]
            row["scatter_runs_N"] = [p[0], p[1]]
            row["scatter_run_dir"] = p[2]
        rows.append(row)
    rows.sort(key=lambda r: r["speed_knots"])
    result = {"rows": rows}
    if len(rows) >= 2:
        lo, hi = rows[0], rows[-1]
        result["ratio_highest_to_lowest_speed"] = hi["steady_ice_resistance_N"] / lo["steady_ice_resistance_N"]
        result["lindqvist_ratio_crushing_bending"] = hi["lindqvist_crushing_bending_N"] / lo["lindqvist_crushing_bending_N"]
        result["speeds_compared_knots"] = [lo["speed_knots"], hi["speed_knots"]]
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "validation_speed.json"), "w") as f:
        json.dump(result, f, indent=1)

    xs = np.linspace(2, 7, 11)
    curve = [lindqvist(a.floe, v) for v in xs]
    cb = np.array([c["lindqvist_crushing_N"] + c["lindqvist_bending_N"] for c in curve])
    fn = xs * KNOT / np.sqrt(9.81 * np.array([c["ice_thickness_m"] for c in curve]))
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.plot(xs, np.array([c["lindqvist_total_N"] for c in curve]) / 1e6, "-", color="C3", label="Lindqvist total")
    ax.plot(xs, cb / 1e6, "--", color="C3", label="Lindqvist crushing + bending")
    ax.plot(xs, cb / (1 + 1.4 * fn) / 1e6, ":", color="C3", label="Lindqvist crushing + bending, static")
    ax.plot(xs, np.array([c["riska_total_N"] for c in curve]) / 1e6, "-.", color="C2", label="Riska et al. (1997)")
    x = np.array([r["speed_knots"] for r in rows])
    y = np.array([r["steady_ice_resistance_N"] for r in rows]) / 1e6
    ax.plot(x, y, "o-", color="C0", label="floe PD-FEM: steady_ice_resistance_N")
    for r in rows:
        R = r["steady_ice_resistance_N"] / 1e6
        if "scatter_runs_N" in r:
            lo, hi = min(r["scatter_runs_N"]) / 1e6, max(r["scatter_runs_N"]) / 1e6
            ax.errorbar([r["speed_knots"]], [R], yerr=[[R - lo], [hi - R]], fmt="none", ecolor="C0", capsize=5, lw=2)
        if r["window_means_2s_N"]:
            lo, hi = min(r["window_means_2s_N"]) / 1e6, max(r["window_means_2s_N"]) / 1e6
            ax.errorbar([r["speed_knots"] + 0.06], [R], yerr=[[R - lo], [hi - R]], fmt="none", ecolor="C0",
                        capsize=3, lw=0.8, alpha=0.6)
    ax.set_xlabel("speed [kn]")
    ax.set_ylabel("ice resistance [MN]")
    ax.set_title("ship_ice_validation (2 layers, dx = 0.5 m, h = 1 m): steady window\n"
                 "thick bars: two runs (sheet moved 1e-6 m); thin: 2-s window means", fontsize=9)
    png = os.path.join(a.out, "validation_speed.png")
    save_figure(fig, ax, png)

    print("| speed [kn] | steady resistance [MN] | 2-s windows [MN] | Lindqvist c+b [MN] | error | "
          "Lindqvist total [MN] | Riska [MN] | steps | wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['speed_knots']:g} | {r['steady_ice_resistance_N'] / 1e6:.3f} | {window_span(r['window_means_2s_N'])} | "
              f"{r['lindqvist_crushing_bending_N'] / 1e6:.3f} | {100 * r['error_vs_crushing_bending']:+.1f} % | "
              f"{r['lindqvist_total_N'] / 1e6:.3f} | {r['riska_total_N'] / 1e6:.3f} | {r['steps']} | {r['wall_s']:.0f} |")
    if "ratio_highest_to_lowest_speed" in result:
        s = result["speeds_compared_knots"]
        print(f"\nR({s[1]:g} kn) / R({s[0]:g} kn) = {result['ratio_highest_to_lowest_speed']:.3f}; "
              f"Lindqvist crushing + bending: {result['lindqvist_ratio_crushing_bending']:.3f}")
    print(png)


def lindqvist_at(floe, v_kn, h):
    return json.loads(sh([floe, "lindqvist", SCENE, "--set", f"modules.hull.speed_knots={v_kn:g}",
                          "--set", f"modules.hull.ice.thickness={h:g}"]))


def cmd_thickness(a):
    """Thickness sweep at one speed: the log-log slope of floe's steady resistance against
    Lindqvist's crushing + bending (issue 12's band: 1.2-2.0)."""
    rows = []
    for d in a.dirs:
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
        if s.get("scene") != "ship_ice_validation":
            sys.exit(f"{d}: scene {s.get('scene')!r}, not ship_ice_validation")
        h = s["ice_thickness_m"]
        v = round(s["speed_m_per_s"] / KNOT, 6)
        lq = lindqvist_at(a.floe, v, h)
        cb = lq["lindqvist_crushing_N"] + lq["lindqvist_bending_N"]
        R = s["steady_ice_resistance_N"]
        rows.append({"dir": os.path.abspath(d), "ice_thickness_m": h, "speed_knots": v, "steady_ice_resistance_N": R,
                     "steady_ice_resistance_std_N": s["steady_ice_resistance_std_N"],
                     "steady_window_s": s["steady_window_s"], "window_means_2s_N": window_means(d, s),
                     "particles": s.get("particles"), "steps": s["steps"], "wall_s": s["wall_s"],
                     "broken_bonds": s.get("broken_bonds"), "max_particle_speed_m_per_s": max_speed(d, s),
                     "lindqvist_crushing_bending_N": cb,
                     "lindqvist_total_N": lq["lindqvist_total_N"], "riska_total_N": lq["riska_total_N"],
                     "error_vs_crushing_bending": R / cb - 1})
    if a.previous:
        # Rows of runs measured before (their directories may be gone): kept where no run given
        # here has that thickness, with the directory they were measured in.
        with open(a.previous) as f:
            kept = json.load(f)["rows"]
        given = {r["ice_thickness_m"] for r in rows}
        rows += [r for r in kept if r["ice_thickness_m"] not in given]
    rows.sort(key=lambda r: r["ice_thickness_m"])
    if len({r["speed_knots"] for r in rows}) != 1:
        sys.exit("the runs are at different speeds")
    result = {"rows": rows}
    if len({r["ice_thickness_m"] for r in rows}) != len(rows):
        sys.exit("two runs at the same thickness: give one run per thickness")
    if len(rows) >= 2:
        lo, hi = rows[0], rows[-1]
        lh = math.log(hi["ice_thickness_m"] / lo["ice_thickness_m"])
        result["thickness_exponent"] = math.log(hi["steady_ice_resistance_N"] / lo["steady_ice_resistance_N"]) / lh
        result["lindqvist_exponent_crushing_bending"] = (
            math.log(hi["lindqvist_crushing_bending_N"] / lo["lindqvist_crushing_bending_N"]) / lh)
        result["thicknesses_compared_m"] = [lo["ice_thickness_m"], hi["ice_thickness_m"]]
    if len(rows) >= 3:
        # The least-squares slope through every point, beside the end-to-end one.
        lx = np.log([r["ice_thickness_m"] for r in rows])
        result["thickness_exponent_fit"] = float(np.polyfit(lx, np.log([r["steady_ice_resistance_N"] for r in rows]), 1)[0])
        result["lindqvist_exponent_fit"] = float(
            np.polyfit(lx, np.log([r["lindqvist_crushing_bending_N"] for r in rows]), 1)[0])
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "validation_thickness.json"), "w") as f:
        json.dump(result, f, indent=1)

    v = rows[0]["speed_knots"]
    hs = np.linspace(0.4, 1.1, 15)
    curve = [lindqvist_at(a.floe, v, h) for h in hs]
    cb = np.array([c["lindqvist_crushing_N"] + c["lindqvist_bending_N"] for c in curve])
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.loglog(hs, np.array([c["lindqvist_total_N"] for c in curve]) / 1e6, "-", color="C3", label="Lindqvist total")
    ax.loglog(hs, cb / 1e6, "--", color="C3", label="Lindqvist crushing + bending")
    ax.loglog(hs, np.array([c["riska_total_N"] for c in curve]) / 1e6, "-.", color="C2", label="Riska et al. (1997)")
    x = [r["ice_thickness_m"] for r in rows]
    y = [r["steady_ice_resistance_N"] / 1e6 for r in rows]
    ax.loglog(x, y, "o-", color="C0", label="floe PD-FEM: steady_ice_resistance_N")
    for r in rows:
        if r["window_means_2s_N"]:
            R = r["steady_ice_resistance_N"] / 1e6
            lo_, hi_ = min(r["window_means_2s_N"]) / 1e6, max(r["window_means_2s_N"]) / 1e6
            ax.errorbar([r["ice_thickness_m"]], [R], yerr=[[max(R - lo_, 0.0)], [max(hi_ - R, 0.0)]], fmt="none", ecolor="C0",
                        capsize=3, lw=0.8, alpha=0.6)
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
        axis.set_minor_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    ax.set_xlabel("ice thickness h [m]")
    ax.set_ylabel("ice resistance [MN]")
    title = f"ship_ice_validation at {v:g} kn (2 layers, dx = h/2): steady window; bars: 2-s window means"
    if "thickness_exponent" in result:
        title += (f"\nexponent {result['thickness_exponent']:.2f} (Lindqvist c+b "
                  f"{result['lindqvist_exponent_crushing_bending']:.2f}; issue band 1.2-2.0)")
    ax.set_title(title, fontsize=8)
    png = os.path.join(a.out, "validation_thickness.png")
    save_figure(fig, ax, png, which="both")
    print("| h [m] | particles | steady resistance [MN] | 2-s windows [MN] | Lindqvist c+b [MN] | error | Riska [MN] "
          "| steps | wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['ice_thickness_m']:g} | {r['particles']} | {r['steady_ice_resistance_N'] / 1e6:.3f} | "
              f"{window_span(r['window_means_2s_N'])} | "
              f"{r['lindqvist_crushing_bending_N'] / 1e6:.3f} | {100 * r['error_vs_crushing_bending']:+.1f} % | "
              f"{r['riska_total_N'] / 1e6:.3f} | {r['steps']} | {r['wall_s']:.0f} |")
    if "thickness_exponent" in result:
        print(f"\nthickness exponent {result['thickness_exponent']:.3f}; Lindqvist crushing + bending "
              f"{result['lindqvist_exponent_crushing_bending']:.3f}")
    if "thickness_exponent_fit" in result:
        print(f"least-squares exponent over all {len(rows)} thicknesses {result['thickness_exponent_fit']:.3f}; "
              f"Lindqvist {result['lindqvist_exponent_fit']:.3f}")
    print(png)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--speeds", type=float, nargs="+", required=True)
    r.add_argument("--out", required=True)
    r.add_argument("--window", type=float, default=10.3, help="seconds with the whole bow breadth in the ice")
    r.add_argument("--thickness", type=float, default=1.0,
                   help="ice thickness [m] (default the scene's 1.0; 2 PD layers at any thickness)")
    r.add_argument("--set", action="append", default=[])
    r.add_argument("--dry-run", action="store_true", help="print the commands only")
    r.add_argument("--parallel", type=int, default=1,
                   help="cases run at once, each pinned to one core with one PD thread (default 1)")
    p = sub.add_parser("plot")
    p.add_argument("dirs", nargs="+")
    p.add_argument("--pair", nargs=2, action="append", metavar=("REF", "RUN"))
    p.add_argument("--out", required=True)
    t = sub.add_parser("thickness", help="thickness sweep at one speed: log-log exponent, validation_thickness.png")
    t.add_argument("dirs", nargs="+")
    t.add_argument("--out", required=True)
    t.add_argument("--previous", metavar="JSON",
                   help="an earlier validation_thickness.json whose rows are kept for the thicknesses not run here")
    for q in (r, p, t):
        q.add_argument("--floe", default=os.path.join(ROOT, "build", "bin", "floe"))
    a = ap.parse_args()
    {"run": cmd_run, "plot": cmd_plot, "thickness": cmd_thickness}[a.cmd](a)


if __name__ == "__main__":
    main()
