# expect: modules.pd.short_range.coefficient
# line: 11
modules:
  pd:
    exec: floe-pd
    dimension: 3
    dx: 0.5
    material: {youngs_modulus: 6.83e9, density: 894}
    regions: [{min: [0, 0, 0], max: [4, 4, 1]}]
    short_range:
      coefficient: -15
exchanges: []
time:
  dt: auto
  steps: 1
