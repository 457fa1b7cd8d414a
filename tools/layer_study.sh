#!/bin/bash
# The 2 -> 4 layer check of issue 12 on a 20 x 12 m cut of configs/ship_ice_small.yaml (x = 20 m
# and y = +-6 m edges fixed, a horizon wide), 3 s at 3 kn: the sheet with the bending-calibrated
# bonds (flexural_strength, compressive_strength: the scene as shipped) and with s0 = sigma_f / E
# (the bonds before, compressive limit 4 s0), each at dx = 0.5 m (2 layers) and 0.25 m (4 layers).
# About 40 min of CPU on the 2-core machine (the 4-layer runs dominate). docs/ship.md, "The
# sheet's bending strength". Usage: tools/layer_study.sh OUT_DIR [FLOE_BINARY]
# Environment: LAWS (default "flexural sigma_over_E"), DXS (default "0.5 0.25"), SETS (more --set
# arguments for every run, e.g. SETS="--set modules.pd.contact.crushing_pressure=2.8e6"), JOBS
# (runs at once, default 1; with 2, give each one thread: SETS="--set modules.pd.threads=1"),
# LENGTH (the cut's length in x, default 20 m; its far edge is fixed), HALF_WIDTH (the cut's half
# width in y, default 6 m; its side edges are fixed), END (the simulated time, default 3 s).
set -euo pipefail
out=${1:?usage: tools/layer_study.sh OUT_DIR [FLOE_BINARY]}
floe=${2:-build/bin/floe}
src=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
sed -e '/^  steps: /d' "$src/configs/ship_ice_small.yaml" > "$out/flexural.yaml"   # time.end below
sed -e '/^  steps: /d' -e 's|^      flexural_strength: 2.96e6.*|      critical_stretch: 4.334e-4|' \
    -e 's|^      compressive_strength: 11.84e6.*|      compressive_factor: 4|' "$src/configs/ship_ice_small.yaml" > "$out/sigma_over_E.yaml"
laws=${LAWS:-flexural sigma_over_E}
dxs=${DXS:-0.5 0.25}
jobs=${JOBS:-1}
length=${LENGTH:-20}
hw=${HALF_WIDTH:-6}
end=${END:-3.0}
for law in $laws; do
  for dx in $dxs; do
    d=$(python3 -c "print(3 * $dx)")
    run="$out/${law}_dx$dx"
    rm -rf "$run"
    "$floe" run "$out/$law.yaml" --out "$run" --quiet --set modules.pd.dx=$dx \
      --set "modules.pd.regions=[{min: [0.0, -$hw, -0.8722], max: [$length, $hw, 0.1278]}]" \
      --set "modules.pd.boundary=[{min: [$(python3 -c "print($length - $d)"), -$hw, -0.8722], max: [$length, $hw, 0.1278], type: fixed}, {min: [0.0, -$hw, -0.8722], max: [$length, $(python3 -c "print(-$hw + $d)"), 0.1278], type: fixed}, {min: [0.0, $(python3 -c "print($hw - $d)"), -0.8722], max: [$length, $hw, 0.1278], type: fixed}]" \
      --set time.end=$end --set output.fields=0 ${SETS:-} &
    while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n; done
  done
done
wait
/usr/bin/python3 - "$out" "$laws" "$dxs" <<'PY'
import json, sys, os
out, laws, dxs = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
print("| bonds | dx [m] | s0 | time-averaged resistance [kN] | max [kN] | broken bonds |")
for law in laws:
    for dx in dxs:
        s = json.load(open(os.path.join(out, f"{law}_dx{dx}", "summary.json")))
        print(f"| {law} | {dx} | {s['critical_stretch']:.4g} | {s['time_averaged_ice_resistance_N']/1e3:.0f} | "
              f"{s['max_ice_resistance_N']/1e3:.0f} | {s['broken_bonds']:.0f} |")
PY
