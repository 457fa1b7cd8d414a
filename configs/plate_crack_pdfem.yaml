# Paper Section 4.2, coupled model (Figs 7-8): the 50 x 50 mm plate with a 10 mm central crack
# of configs/plate_crack_pd.yaml (same material, origin at the plate centre, pre-crack along
# y = 0, 20 m/s on the top and bottom edges; see that file for why not 50 mm/s), with PD only
# in the centre strip |y| < 12.5 mm (200 x 100 particles at dx = 0.25 mm, delta = 3 dx) and
# two FEM regions 12.5 < |y| < 25 mm of 8 x 2 plane-stress quads of 6.25 mm each. The row of
# quads next to the strip on each side is the interface: it holds 3 layers of embedded PD
# points (12.5 < |y| < 13.25 mm). Loading: the FEM edges y = +-25 mm move at +-20 m/s in y
# (the PD-only scene pulls 3 boundary layers of particles beyond |y| = 25 mm instead).
#   floe run configs/plate_crack_pdfem.yaml --out /tmp/plate_pdfem
#   /usr/bin/python3 tools/compare_plate.py /tmp/plate /tmp/plate_pdfem     (against the PD-only run)
scene: plate_crack_pdfem
modules:
  fem:
    exec: floe-fem
    analysis: dynamic
    element: quad4
    formulation: incompatible
    thickness: 1.0e-3
    material: {E: 192.0e9, nu: 0.3333, rho: 8000}
    # The paper's 16 quads of 6.25 mm per region. They pass the edge load to the strip too early
    # (first broken bond at step 170, PD only 220): half-way (steps 350-400) the tips are 3 dx
    # ahead; divisions [32, 8, 1] keep them within 2 dx throughout (docs/coupling.md).
    mesh:
      boxes:
        - {origin: [-0.025, 0.0125, 0], size: [0.05, 0.0125, 0], divisions: [8, 2, 1]}
        - {origin: [-0.025, -0.025, 0], size: [0.05, 0.0125, 0], divisions: [8, 2, 1]}
    velocity:
      - {face: ymax, value: [0, 20.0, 0], components: y}
      - {face: ymin, value: [0, -20.0, 0], components: y}
    interface: {box: {min: [-0.025, -0.016, 0], max: [0.025, 0.016, 0]}}
  pd:
    exec: floe-pd
    dimension: 2
    dx: 2.5e-4
    horizon_factor: 3
    thickness: 1.0e-3
    material:
      youngs_modulus: 192.0e9
      poissons_ratio: 0.3333
      density: 8000
      critical_stretch: 0.04472
    surface_correction: true
    regions:
      - {min: [-0.025, -0.0125], max: [0.025, 0.0125]}
    embedded:
      - {min: [-0.025, 0.0125], max: [0.025, 0.01325]}
      - {min: [-0.025, -0.01325], max: [0.025, -0.0125]}
    precracks:
      - {from: [-0.005, 0.0], to: [0.005, 0.0]}
    crack_tip: {line_y: 0.0, damage_threshold: 0.35}
exchanges:
  - from: fem/interface.displacement
    to: pd/embedded.displacement
    mapping: cell-interpolation
  - from: pd/embedded.force
    to: fem/interface.force
    mapping: cell-interpolation
time:
  # The PD-only scene's dt (0.8 x its stable limit, with the boundary layers), so both runs end
  # at the same time; the coupled scene's own limit is 5.21e-8 s (dt: auto gives 4.17e-8 s).
  dt: 3.8702158762677745e-08
  steps: 1000
output:
  interval: 10
  fields: 0
