# expect: modules.pd.regions.0.max: must not be below min
# line: 12
modules:
  pd:
    exec: floe-pd
    dimension: 2
    dx: 1.0e-3
    horizon_factor: 3
    thickness: 1.0e-3
    material: {youngs_modulus: 1.0e9, density: 900, critical_stretch: 0.01}
    regions:
      - {min: [0.01, 0], max: [0, 0.01]}
    boundary:
      - {min: [0, 0], max: [0.01, 0.001], type: fixed}
exchanges: []
time:
  dt: auto
  steps: 10
output:
  interval: 5
