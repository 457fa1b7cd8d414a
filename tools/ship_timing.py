#!/usr/bin/python3
"""Time per step of the paper's ship scene, PD-FEM (configs/ship_ice.yaml) against PD only
(configs/ship_ice_pd.yaml), as in the paper's Table 4: each scene is run for SHORT and LONG steps,
interleaved, REPEAT times; time per step = (wall(LONG) - wall(SHORT)) / (LONG - SHORT) from
summary.json's wall_s, so setup is excluded. Prints one JSON object (medians, pairwise ratios).

    /usr/bin/python3 tools/ship_timing.py [--repeat 3] [--short 100] [--long 400] [--bin build/bin]

(100 and 400 steps: the 10/50-step difference of the earlier default was dominated by noise on
the 2-core machine, 22-29 ms against 16-22 ms for the same scene; docs/performance.md.)

Uses only the Python standard library.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile


def run(floe, scene, steps, out):
    cmd = [floe, "run", scene, "--out", out, "--set", f"time.steps={steps}", "--set", "output.fields=0"]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stdout[-2000:]}")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--short", type=int, default=100)
    ap.add_argument("--long", type=int, default=400)
    ap.add_argument("--bin", default="build/bin")
    a = ap.parse_args()
    if not a.long > a.short > 0:
        sys.exit("--long must be larger than --short, both positive")
    floe = os.path.join(a.bin, "floe")
    scenes = {"pdfem": "configs/ship_ice.yaml", "pd": "configs/ship_ice_pd.yaml"}
    per_step = {k: [] for k in scenes}
    dt = {}
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(a.repeat):
            for key, scene in scenes.items():
                w = {}
                for n in (a.short, a.long):
                    s = run(floe, scene, n, os.path.join(tmp, f"{key}_{n}_{i}"))
                    w[n] = s["wall_s"]
                    dt[key] = s["dt"]
                per_step[key].append((w[a.long] - w[a.short]) / (a.long - a.short))
                print(f"run {i + 1}: {key} {per_step[key][-1] * 1e3:.1f} ms/step", file=sys.stderr)
    med = {k: statistics.median(v) for k, v in per_step.items()}
    ratios = [p / q for p, q in zip(per_step["pd"], per_step["pdfem"])]
    print(json.dumps({
        "ms_per_step": {k: [round(x * 1e3, 2) for x in v] for k, v in per_step.items()},
        "median_ms_per_step": {k: round(v * 1e3, 2) for k, v in med.items()},
        "dt_s": dt,
        "minutes_per_simulated_s": {k: round(med[k] / dt[k] / 60, 2) for k in med},
        "pd_over_pdfem_per_step": {"pairwise": [round(r, 3) for r in ratios], "median": round(statistics.median(ratios), 3)},
        "pd_over_pdfem_per_simulated_s": round(med["pd"] / dt["pd"] / (med["pdfem"] / dt["pdfem"]), 3),
    }, indent=1))


if __name__ == "__main__":
    main()
