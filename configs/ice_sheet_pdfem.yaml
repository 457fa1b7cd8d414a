# Paper Section 5 (Fig. 10): the floating level-ice sheet with the FEM far field, at rest (no ship;
# issue 6 item 3). A PD region of Table 3 ice (the values of configs/ship_ice_small.yaml: E 6.83 GPa,
# nu 0.25, rho_i 894, 1 m thick, dx = 0.5 m, delta = 3 dx, 2 particle layers) of 10 x 10 m in the
# middle of a 30 x 30 m floating FEM far field of 2 x 2 x 1 m hex8 elements (the paper's element
# size). The ring of FEM elements next to the PD region (5 < |x| or |y| < 7 m) is the interface: it
# holds 3 layers of embedded PD points (5 < |x| or |y| < 6.5 m), cell-interpolation both ways, as
# in configs/plate_crack_pdfem.yaml. Outer FEM edges fixed. docs/floating.md.
#   floe run configs/ice_sheet_pdfem.yaml --out /tmp/sheet
#   ctest -R floating                                (max |u| < 1e-6 m after 1 s, PD and FEM)
# Frame: z up, still-water level z = 0; the sheet floats at its equilibrium, 0.8722 m below the
# waterline and 0.1278 m above it (rho_i / rho_w h = 0.87220 m).
#
# Floating FEM: the module's Winkler foundation is a spring k u referenced at u = 0, and gravity is
# a load m g; gravity plus the foundation alone would sink the far field towards u_z = -rho_i h /
# rho_w = -0.872 m. So buoyancy at the floating draft is given as a constant load and only its
# change with the heave as the foundation (k = rho_w g = 10055.25 N/m^3 on the bottom face): weight
# and buoyancy cancel at u = 0. The constant part is distributed through the depth as the PD
# particles get it (eq. 19-21: buoyancy per particle from its immersed height): with one hex8
# through the 1 m, each node carries the weight of half the column (lumped mass), and gets the
# buoyancy of its half: bottom nodes rho_w g 0.5 m = 5027.625 Pa (fully immersed), top nodes
# rho_w g 0.3722 m = 3742.515 Pa (immersed up to z = 0); sum rho_i g h = 8770.14 Pa. Then the FEM
# column is compressed exactly as the PD one (net -+642.6 N/m^2 on the top / bottom nodes, as the
# PD layers' -+1285 N/m^3 x 0.5 m) and the interface sees no mismatch: max |u| 1.2e-7 m over 1 s.
# The hydrostatically exact alternative, all 8770.14 Pa on the bottom face, compresses the FEM
# column 6.8x more than PD's and gives 9e-7 m (docs/floating.md).
scene: ice_sheet_pdfem
modules:
  fem:
    exec: floe-fem
    analysis: dynamic
    element: hex8
    formulation: incompatible
    material: {E: 6.83e9, nu: 0.25, rho: 894}
    mesh:
      boxes:                       # the 30 x 30 m ring around the PD region |x|, |y| < 5 m
        - {origin: [-15.0, -15.0, -0.8722], size: [30.0, 10.0, 1.0], divisions: [15, 5, 1]}
        - {origin: [-15.0, 5.0, -0.8722], size: [30.0, 10.0, 1.0], divisions: [15, 5, 1]}
        - {origin: [-15.0, -5.0, -0.8722], size: [10.0, 10.0, 1.0], divisions: [5, 5, 1]}
        - {origin: [5.0, -5.0, -0.8722], size: [10.0, 10.0, 1.0], divisions: [5, 5, 1]}
    fixed:
      - {face: xmin, components: xyz}
      - {face: xmax, components: xyz}
      - {face: ymin, components: xyz}
      - {face: ymax, components: xyz}
    gravity: [0, 0, -9.81]
    tractions:                     # buoyancy at the floating draft, split as PD's eq. 19-21 (above)
      - {face: zmin, value: [0, 0, 5027.625]}
      - {face: zmax, value: [0, 0, 3742.515]}
    winkler:                       # its change with the heave: k = rho_w g
      - {face: zmin, stiffness: 10055.25, component: z}
    initial_state: rest            # u = 0: static would be the same here; docs/floating.md (PD guard)
    # the first element ring (centroids at |x| or |y| = 6 m)
    interface: {box: {min: [-7.01, -7.01, -1.0], max: [7.01, 7.01, 0.2]}}
  pd:
    exec: floe-pd
    dimension: 3
    dx: 0.5
    horizon_factor: 3
    origin: [-6.5, -6.5, -0.8722]  # sites at origin + (i + 1/2) dx: 2 layers in z
    material:
      youngs_modulus: 6.83e9
      poissons_ratio: 0.25
      density: 894
      critical_stretch: 4.334e-4   # sigma_f / E, as configs/ship_ice_small.yaml
      compressive_factor: 4
    surface_correction: true
    regions:
      - {min: [-5.0, -5.0, -0.8722], max: [5.0, 5.0, 0.1278]}
    embedded:                      # 3 layers (1.5 m = delta) in the interface ring
      - {min: [-6.5, -6.5, -0.8722], max: [6.5, -5.0, 0.1278]}
      - {min: [-6.5, 5.0, -0.8722], max: [6.5, 6.5, 0.1278]}
      - {min: [-6.5, -5.0, -0.8722], max: [-5.0, 5.0, 0.1278]}
      - {min: [5.0, -5.0, -0.8722], max: [6.5, 5.0, 0.1278]}
    # eq. 19-21, level omitted: the floating equilibrium (z = 0) from the real particles' z extent
    water: {density: 1025, gravity: 9.81}
    threads: 1
    energy: false
exchanges:
  - from: fem/interface.displacement
    to: pd/embedded.displacement
    mapping: cell-interpolation
  - from: pd/embedded.force
    to: fem/interface.force
    mapping: cell-interpolation
time:
  dt: auto
  safety: 0.8
  steps: 11400                     # ~1 s at the auto dt (0.8 x the PD limit; see docs/floating.md)
output:
  interval: 100
  fields: 11400
