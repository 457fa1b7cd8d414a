# PD-only counterpart of configs/ice_sheet_pdfem.yaml for the cost comparison (docs/floating.md):
# the same 30 x 30 x 1 m floating sheet, Table 3 ice, dx = 0.5 m, delta = 3 dx, 2 layers
# (7200 particles), PD everywhere, outer edges fixed (a delta-wide layer), no ship.
#   floe run tests/unit/floating/ice_sheet_pd.yaml --out /tmp/sheet_pd
scene: ice_sheet_pd
modules:
  pd:
    exec: floe-pd
    dimension: 3
    dx: 0.5
    horizon_factor: 3
    origin: [-15.0, -15.0, -0.8722]
    material:
      youngs_modulus: 6.83e9
      poissons_ratio: 0.25
      density: 894
      critical_stretch: 4.334e-4
      compressive_factor: 4
    surface_correction: true
    regions:
      - {min: [-15.0, -15.0, -0.8722], max: [15.0, 15.0, 0.1278]}
    boundary:
      - {min: [-15.0, -15.0, -0.8722], max: [-13.5, 15.0, 0.1278], type: fixed}
      - {min: [13.5, -15.0, -0.8722], max: [15.0, 15.0, 0.1278], type: fixed}
      - {min: [-15.0, -15.0, -0.8722], max: [15.0, -13.5, 0.1278], type: fixed}
      - {min: [-15.0, 13.5, -0.8722], max: [15.0, 15.0, 0.1278], type: fixed}
    water: {density: 1025, gravity: 9.81}
    threads: 1
    energy: false
time:
  dt: auto
  safety: 0.8
  steps: 11400
output:
  interval: 100
  fields: 11400
