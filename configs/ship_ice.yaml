# The paper's ship-ice model (Section 5.1.4, Fig. 10): Xuelong bow (Table 2) at 3 kn into 1 m level
# ice (Table 3). PD where the ice breaks: 70 m (x, direction of motion) x 40 m (y) at dx = 0.25 m,
# delta = 3 dx, 4 layers: 280 x 160 x 4 = 179,200 particles (the paper: ~187,840 PD nodes incl.
# embedded layers). FEM far field: 2 x 2 x 1 m hex8 out to 100 (x) x 100 (y) m on the three sides
# the ship does not enter (x = 0 is the open edge, as in the paper), floating on a Winkler
# foundation with gravity and the buoyancy at the floating draft split as PD's eq. 19-21
# (configs/ice_sheet_pdfem.yaml, docs/floating.md: that sheet stays at rest to 1.2e-7 m over 1 s).
# The first FEM ring (x in [70, 72], |y| in [20, 22]) holds 3 layers of embedded PD points
# (0.75 m = delta); cell-interpolation both ways (eq. 9 and its transpose, eq. 6). Outer FEM
# faces x = 100, y = +-50 fixed. PD only, over the same 100 x 100 m: configs/ship_ice_pd.yaml.
#   floe check configs/ship_ice.yaml
#   floe run configs/ship_ice.yaml --out /tmp/ship_full --set time.steps=20 --set output.fields=0
# A full run is ~12 s of sailing (the bow crosses ~17 m of ice): ~2.2e5 steps (docs/ship.md).
scene: ship_ice
modules:
  fem:
    exec: floe-fem
    analysis: dynamic
    element: hex8
    formulation: incompatible
    material: {E: 6.83e9, nu: 0.25, rho: 894}
    mesh:
      boxes:                       # around the PD region x in [0, 70], |y| < 20 (x = 0 open)
        - {origin: [0.0, -50.0, -0.8722], size: [100.0, 30.0, 1.0], divisions: [50, 15, 1]}
        - {origin: [0.0, 20.0, -0.8722], size: [100.0, 30.0, 1.0], divisions: [50, 15, 1]}
        - {origin: [70.0, -20.0, -0.8722], size: [30.0, 40.0, 1.0], divisions: [15, 20, 1]}
    fixed:
      - {face: xmax, components: xyz}
      - {face: ymin, components: xyz}
      - {face: ymax, components: xyz}
    gravity: [0, 0, -9.81]
    tractions:                     # buoyancy at the floating draft, split as PD's eq. 19-21
      - {face: zmin, value: [0, 0, 5027.625]}
      - {face: zmax, value: [0, 0, 3742.515]}
    winkler:                       # its change with the heave: k = rho_w g
      - {face: zmin, stiffness: 10055.25, component: z}
    initial_state: rest
    # the first element ring next to the PD region (centroids at x = 71 or |y| = 21)
    interface: {box: {min: [-0.01, -22.01, -1.0], max: [72.01, 22.01, 0.2]}}
  pd:
    exec: floe-pd
    dimension: 3
    dx: 0.25
    horizon_factor: 3
    origin: [0.0, 0.0, -0.8722]      # 4 layers, floating equilibrium about z = 0
    material:
      youngs_modulus: 6.83e9
      poissons_ratio: 0.25
      density: 894
      # Bonds fail where the sheet's bending moment reaches sigma_f h^2 / 6 (Table 3's bending
      # strength as a beam test defines it), as in ship_ice_small.yaml: s0 = 3.67e-4 at these 4
      # layers (docs/pd.md, "A thin sheet in bending"; s0 = sigma_f / E broke it at 1.18 sigma_f).
      # The paper's eq. 18 is `fracture_toughness: 115.0e3` instead (s0 = 1.82e-5 at this delta:
      # bonds failing at 0.12 MPa, the ice shatters; docs/ship.md, "The ice load magnitude").
      flexural_strength: 2.96e6      # sigma_f [Pa] (Table 3)
      # The compressive limit as a stress, |s_c| = sigma_c / E: 4 sigma_f = 11.84 MPa, what these
      # scenes had as 4 s0 with s0 = sigma_f / E (the calibrated s0 must not move it;
      # no independent source for it yet: docs/ship.md, "The sheet's bending strength").
      compressive_strength: 11.84e6  # [Pa]
    regions:
      - {min: [0.0, -20.0, -0.8722], max: [70.0, 20.0, 0.1278]}
    embedded:                        # 3 layers (delta) in the first FEM ring
      - {min: [70.0, -20.75, -0.8722], max: [70.75, 20.75, 0.1278]}
      - {min: [0.0, -20.75, -0.8722], max: [70.0, -20.0, 0.1278]}
      - {min: [0.0, 20.0, -0.8722], max: [70.0, 20.75, 0.1278]}
    water: {density: 1025, gravity: 9.81, drag_coefficient: 1.0}   # drag: not in the paper (docs/ship.md)
    contact: {csh_factor: 5, friction: 0.15, radius_factor: 0.5}
    short_range: {coefficient: 15, distance_factor: 1.35, reference_fraction: 0.9}   # broken ice repels (docs/ship.md)
  hull:
    exec: floe-hull
    geometry: bow
    bow:
      length: 166.0
      breadth: 22.6
      depth: 13.5
      bow_length: 29.6
      draft: 8.0
      stem_angle_deg: 20.0
      waterline_angle_deg: 24.0
      divisions: [20, 12]          # 1062 triangles: waterline within 0.010 m of the exact bow ([10, 6]: 0.083 m)
    start_position: [-0.6, 0.0, 0.0]
    heading: [1.0, 0.0, 0.0]
    speed_knots: 3.0
    moment_reference: [0.0, 0.0, 0.0]
    # Lindqvist's (1989) resistance for this hull and ice, reported in summary.json and by
    # `floe lindqvist` (docs/hull.md). Table 3 ice; thickness must equal the PD sheet's z extent
    # above (the hull cannot see PD's section: the value is duplicated, tests/unit/ship checks it).
    ice: {thickness: 1.0, bending_strength: 2.96e6, youngs_modulus: 6.83e9, poissons_ratio: 0.25,
          density: 894, water_density: 1025, gravity: 9.81, friction: 0.15}
exchanges:
  - {from: fem/interface.displacement, to: pd/embedded.displacement, mapping: cell-interpolation}
  - {from: pd/embedded.force, to: fem/interface.force, mapping: cell-interpolation}
  - {from: hull/surface.position, to: pd/hull.position, mapping: identity}
  - {from: pd/hull.force, to: hull/surface.force, mapping: identity}
time:
  dt: auto
  safety: 0.8
  steps: 218000                   # 12.0 s at the auto dt 5.504e-5 s (0.8 x 6.880e-5)
output:
  interval: 10
  fields: 20000
