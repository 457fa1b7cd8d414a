# expect: modules.pd.connect: plain tcp on a non-loopback address
# line: 6
modules:
  pd:
    exec: floe-pd
    connect: tcp://0.0.0.0:5599
    dimension: 2
    dx: 1.0e-3
    horizon_factor: 3
    thickness: 1.0e-3
    material: {youngs_modulus: 1.0e9, density: 900, critical_stretch: 0.01}
    regions:
      - {min: [0, 0], max: [0.01, 0.01]}
    boundary:
      - {min: [0, 0], max: [0.01, 0.001], type: fixed}
exchanges: []
time:
  dt: auto
  steps: 10
output:
  interval: 5
