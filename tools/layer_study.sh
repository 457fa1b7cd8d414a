#!/bin/bash
# The 2 -> 4 layer check of issue 12 on a 20 x 12 m cut of configs/ship_ice_small.yaml (x = 20 m
# and y = +-6 m edges fixed, a horizon wide), 3 s at 3 kn: the sheet with the bending-calibrated
# bonds (flexural_strength, compressive_strength: the scene as shipped) and with s0 = sigma_f / E
# (the bonds before, compressive limit 4 s0), each at dx = 0.5 m (2 layers) and 0.25 m (4 layers).
# About 40 min of CPU on the 2-core machine (the 4-layer runs dominate). docs/ship.md, "The
# sheet's bending strength". Usage: tools/layer_study.sh OUT_DIR [FLOE_BINARY]
set -euo pipefail
out=${1:?usage: tools/layer_study.sh OUT_DIR [FLOE_BINARY]}
floe=${2:-build/bin/floe}
src=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
cp "$src/configs/ship_ice_small.yaml" "$out/flexural.yaml"
sed -e 's|^      flexural_strength: 2.96e6.*|      critical_stretch: 4.334e-4|' \
    -e 's|^      compressive_strength: 11.84e6.*|      compressive_factor: 4|' "$src/configs/ship_ice_small.yaml" > "$out/sigma_over_E.yaml"
for law in flexural sigma_over_E; do
  for dx in 0.5 0.25; do
    d=$(python3 -c "print(3 * $dx)")
    steps=$(python3 -c "print({'0.5': 42083, '0.25': 73502}['$dx'])")   # 3.0 s at the auto dt
    run="$out/${law}_dx$dx"
    rm -rf "$run"
    "$floe" run "$out/$law.yaml" --out "$run" --quiet --set modules.pd.dx=$dx \
      --set "modules.pd.regions=[{min: [0.0, -6.0, -0.8722], max: [20.0, 6.0, 0.1278]}]" \
      --set "modules.pd.boundary=[{min: [$(python3 -c "print(20 - $d)"), -6.0, -0.8722], max: [20.0, 6.0, 0.1278], type: fixed}, {min: [0.0, -6.0, -0.8722], max: [20.0, $(python3 -c "print(-6 + $d)"), 0.1278], type: fixed}, {min: [0.0, $(python3 -c "print(6 - $d)"), -0.8722], max: [20.0, 6.0, 0.1278], type: fixed}]" \
      --set time.steps=$steps --set output.fields=0
  done
done
/usr/bin/python3 - "$out" <<'PY'
import json, sys, os
out = sys.argv[1]
print("| bonds | dx [m] | s0 | time-averaged resistance [kN] | max [kN] | broken bonds |")
for law in ("flexural", "sigma_over_E"):
    for dx in ("0.5", "0.25"):
        s = json.load(open(os.path.join(out, f"{law}_dx{dx}", "summary.json")))
        print(f"| {law} | {dx} | {s['critical_stretch']:.4g} | {s['time_averaged_ice_resistance_N']/1e3:.0f} | "
              f"{s['max_ice_resistance_N']/1e3:.0f} | {s['broken_bonds']:.0f} |")
PY
