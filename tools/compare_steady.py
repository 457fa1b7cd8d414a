#!/usr/bin/python3
"""The steady ice resistance of two runs of one scene, window by window (issue 12's run-to-run scatter).

    /usr/bin/python3 tools/compare_steady.py REF_DIR RUN_DIR [--windows 2 5]

REF_DIR, RUN_DIR: finished runs of a ship scene (summary.json with steady_window_s, results.h5
with the hull's records). Prints steady_ice_resistance_N, its std, the median of the hull's -Fx
records in REF_DIR's steady window, resistance_by_region_N, broken bonds and floes of both, and
the mean of -Fx in consecutive windows of each length (s) inside the steady window, with the
relative difference RUN / REF - 1. Example (docs/ship.md):

    floe run configs/ship_ice_validation.yaml --out /tmp/v
    floe run configs/ship_ice_validation.yaml --out /tmp/v2 --set modules.pd.origin.2=-0.8721990
    /usr/bin/python3 tools/compare_steady.py /tmp/v /tmp/v2
"""
import argparse
import json
import os
import sys

import h5py
import numpy as np


def load(d):
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    with h5py.File(os.path.join(d, "results.h5"), "r") as f:
        if "hull/ice_force_x_N" not in f:
            sys.exit(f"{d}/results.h5 has no hull/ice_force_x_N: not a ship run")
        return s, f["time"][:], -f["hull/ice_force_x_N"][:]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("ref")
    ap.add_argument("run")
    ap.add_argument("--windows", type=float, nargs="+", default=[2.0, 5.0])
    a = ap.parse_args()
    (sa, ta, ra), (sb, tb, rb) = load(a.ref), load(a.run)
    for k in ("steady_ice_resistance_N", "steady_window_s"):
        for d, s in ((a.ref, sa), (a.run, sb)):
            if s.get(k) is None:
                sys.exit(f"{d}/summary.json has no {k}: the run never had the whole bow in the ice")
    lo, hi = sa["steady_window_s"]
    pa, pb = sa["steady_ice_resistance_N"], sb["steady_ice_resistance_N"]
    print(f"steady_ice_resistance_N: {pa / 1e6:.4f} / {pb / 1e6:.4f} MN ({100 * (pb / pa - 1):+.2f} %)")
    print(f"steady_ice_resistance_std_N: {sa['steady_ice_resistance_std_N'] / 1e6:.4f} / "
          f"{sb['steady_ice_resistance_std_N'] / 1e6:.4f} MN")
    ma, mb = (ta >= lo) & (ta <= hi), (tb >= lo) & (tb <= hi)
    print(f"median of -Fx over {lo:.2f}-{hi:.2f} s: {np.median(ra[ma]) / 1e6:.4f} / {np.median(rb[mb]) / 1e6:.4f} MN")
    print(f"resistance_by_region_N: {sa.get('resistance_by_region_N')} / {sb.get('resistance_by_region_N')}")
    for k in ("broken_bonds", "floe_count", "max_ice_resistance_N", "wall_s"):
        print(f"{k}: {sa.get(k)} / {sb.get(k)}")
    for w in a.windows:
        print(f"{w:g}-s windows of the steady part (REF / RUN):")
        for x0 in np.arange(lo, hi - w + 1e-9, w):
            wa, wb = (ta >= x0) & (ta < x0 + w), (tb >= x0) & (tb < x0 + w)
            if wa.any() and wb.any():
                print(f"  {x0:.2f}-{x0 + w:.2f} s: {ra[wa].mean() / 1e6:.3f} / {rb[wb].mean() / 1e6:.3f} MN "
                      f"({100 * (rb[wb].mean() / ra[wa].mean() - 1):+.1f} %)")


if __name__ == "__main__":
    main()
