#!/usr/bin/python3
"""A 20 x 24 m PD cut of configs/ship_ice_validation.yaml with no clamped face near it: the PD
sheet x in [0, 20] m, |y| < 12 m, inside the validation scene's floating FEM far field (2 x 2 x 1 m
hex8 to x = 100 m, |y| = 60 m, those faces fixed; embedded points a horizon deep in the first FEM
ring), for the layer check of issue 12 (docs/ship.md, "Crushing as the only failure at the
contact"). Writes a scene file; run it with floe.

    /usr/bin/python3 tools/cut_pdfem.py OUT.yaml [--dx 0.25] [--crushing-pressure 2.8e6]
                                        [--crushing-failure contact] [--end 2.5] [--fields 0.25]
    build/bin/floe run OUT.yaml --out DIR

--dx 0.5: 2 layers, 0.25: 4 layers (the sheet stays 1 m thick: sites at -0.8722 + (i + 1/2) dx).
--crushing-pressure 0: eq. 28 alone, as the validation scene ships. --fields: seconds between
field outputs (at the auto dt of the PD lattice; 0: none).
"""
import argparse
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--dx", type=float, default=0.25, choices=[0.5, 0.25])
    ap.add_argument("--crushing-pressure", type=float, default=2.8e6)
    ap.add_argument("--crushing-failure", default="contact", choices=["bonds", "contact"])
    ap.add_argument("--end", type=float, default=2.5)
    ap.add_argument("--fields", type=float, default=0.25)
    a = ap.parse_args()
    if a.crushing_failure == "contact" and not a.crushing_pressure > 0:
        sys.exit("cut_pdfem.py: --crushing-failure contact needs --crushing-pressure > 0")
    s = open(os.path.join(ROOT, "configs", "ship_ice_validation.yaml")).read()

    def rep(old, new):
        nonlocal s
        if s.count(old) != 1:
            sys.exit("cut_pdfem.py: configs/ship_ice_validation.yaml changed; not found once: " + old.strip())
        s = s.replace(old, new)

    d = 3 * a.dx  # the horizon: depth of the embedded zone
    rep("""        - {origin: [0.0, -60.0, -0.8722], size: [100.0, 40.0, 1.0], divisions: [50, 20, 1]}
        - {origin: [0.0, 20.0, -0.8722], size: [100.0, 40.0, 1.0], divisions: [50, 20, 1]}
        - {origin: [56.0, -20.0, -0.8722], size: [44.0, 40.0, 1.0], divisions: [22, 20, 1]}""",
        """        - {origin: [0.0, -60.0, -0.8722], size: [100.0, 48.0, 1.0], divisions: [50, 24, 1]}
        - {origin: [0.0, 12.0, -0.8722], size: [100.0, 48.0, 1.0], divisions: [50, 24, 1]}
        - {origin: [20.0, -12.0, -0.8722], size: [80.0, 24.0, 1.0], divisions: [40, 12, 1]}""")
    rep("interface: {box: {min: [-0.01, -22.01, -1.0], max: [58.01, 22.01, 0.2]}}",
        "interface: {box: {min: [-0.01, -14.01, -1.0], max: [22.01, 14.01, 0.2]}}")
    rep("    dx: 0.5                        # [m]", f"    dx: {a.dx}                       # [m]")
    rep("      - {min: [0.0, -20.0, -0.8722], max: [56.0, 20.0, 0.1278]}",
        "      - {min: [0.0, -12.0, -0.8722], max: [20.0, 12.0, 0.1278]}")
    rep("""      - {min: [56.0, -21.5, -0.8722], max: [57.5, 21.5, 0.1278]}
      - {min: [0.0, -21.5, -0.8722], max: [56.0, -20.0, 0.1278]}
      - {min: [0.0, 20.0, -0.8722], max: [56.0, 21.5, 0.1278]}""",
        f"""      - {{min: [20.0, {-12 - d}, -0.8722], max: [{20 + d}, {12 + d}, 0.1278]}}
      - {{min: [0.0, {-12 - d}, -0.8722], max: [20.0, -12.0, 0.1278]}}
      - {{min: [0.0, 12.0, -0.8722], max: [20.0, {12 + d}, 0.1278]}}""")
    contact = "{csh_factor: 5, friction: 0.15, radius_factor: 0.5"
    if a.crushing_pressure > 0:
        contact += f", crushing_pressure: {a.crushing_pressure:g}, crushing_failure: {a.crushing_failure}"
    rep("    contact: {csh_factor: 5, friction: 0.15, radius_factor: 0.5}   # eq. 22-28, mu (Table 2)",
        f"    contact: {contact}}}")
    rep("scene: ship_ice_validation", "scene: ship_ice_cut_pdfem")
    # The auto dt of the PD lattice (0.8 x eq. 14; the contact and FEM limits are larger), for
    # the field interval in steps: 7.177e-5 s at dx = 0.5 m, 4.144e-5 s at 0.25 m (floe check).
    dt = 7.177e-5 if a.dx == 0.5 else 4.144e-5
    s, n = re.subn(r"  steps: 412500.*\n", f"  end: {a.end}\n", s)
    if n != 1:
        sys.exit("cut_pdfem.py: time.steps of the validation scene not found")
    fields = max(1, round(a.fields / dt)) if a.fields > 0 else 0
    s, n = re.subn(r"  fields: 41250.*\n", f"  fields: {fields}\n", s)
    if n != 1:
        sys.exit("cut_pdfem.py: output.fields of the validation scene not found")
    with open(a.out, "w") as f:
        f.write("# Written by tools/cut_pdfem.py " + " ".join(sys.argv[1:]) + " from configs/ship_ice_validation.yaml\n")
        f.write(s)
    print(a.out)


if __name__ == "__main__":
    main()
