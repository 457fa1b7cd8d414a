# expect: modules.pd.short_range: needs dimension 3
# line: 11
modules:
  pd:
    exec: floe-pd
    dimension: 2
    dx: 1.0e-3
    thickness: 1.0e-3
    material: {youngs_modulus: 1.0e9, density: 900}
    regions: [{min: [0, 0], max: [0.01, 0.01]}]
    short_range: {coefficient: 15}
exchanges: []
time:
  dt: auto
  steps: 1
