# configs/ship_ice.yaml with PD everywhere: the same 100 (x) x 100 (y) m sheet of 1 m ice at
# dx = 0.25 m, 4 layers (400 x 400 x 4 = 640,000 particles), outer edges fixed except x = 0, the
# same bow at 3 kn. For the paper's comparison of PD-FEM against PD only (its Table 4: 2.59x);
# our numbers: docs/ship.md.
#   floe run configs/ship_ice_pd.yaml --out /tmp/ship_pd --set time.steps=20 --set output.fields=0
scene: ship_ice_pd
modules:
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
      - {min: [0.0, -50.0, -0.8722], max: [100.0, 50.0, 0.1278]}
    boundary:                        # the outer edges but x = 0, as the FEM far field's
      - {min: [99.25, -50.0, -0.8722], max: [100.0, 50.0, 0.1278], type: fixed}
      - {min: [0.0, -50.0, -0.8722], max: [100.0, -49.25, 0.1278], type: fixed}
      - {min: [0.0, 49.25, -0.8722], max: [100.0, 50.0, 0.1278], type: fixed}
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
  - {from: hull/surface.position, to: pd/hull.position, mapping: identity}
  - {from: pd/hull.force, to: hull/surface.force, mapping: identity}
time:
  dt: auto
  safety: 0.8
  steps: 218000                   # 12.0 s at the auto dt 5.504e-5 s (0.8 x 6.880e-5)
output:
  interval: 10
  fields: 20000
