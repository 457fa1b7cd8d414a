# Steady icebreaking for the Lindqvist comparison: the physics of ship_ice_small.yaml (Table 2
# bow at 3 kn, Table 3 ice 1 m thick, dx = 0.5 m, delta = 3 dx, bonds at sigma_f, water drag,
# short-range forces between broken particles) on a 40 x 40 m sheet (the paper's PD width) and
# 20 s of sailing: the stem reaches x = 30 m, past the bow length (29.6 m), so the whole bow
# breadth B = 22.6 m breaks ice, the state Lindqvist's formula describes. ship_ice_small stops
# at x = 8.6 m with a third of the bow in the ice. About 20 minutes on one core here (docs/ship.md).
#   floe run configs/ship_ice_steady.yaml --out /tmp/steady
#   /usr/bin/python3 tools/plot_ice_load.py /tmp/steady
scene: ship_ice_steady
modules:
  pd:
    exec: floe-pd
    dimension: 3
    dx: 0.5                        # [m]
    horizon_factor: 3              # delta = 1.5 m
    origin: [0.0, 0.0, -0.8722]    # sites at origin + (i + 1/2) dx: 2 layers in z
    material:
      youngs_modulus: 6.83e9       # E (Table 3)
      poissons_ratio: 0.25
      density: 894                 # rho_i
      # Bonds fail where the sheet's bending moment reaches sigma_f h^2 / 6, Table 3's bending
      # strength as the beam test that measures it defines it: s0 from the lattice sheet's own
      # bending stiffness (docs/pd.md, "A thin sheet in bending"): 1.02e-3 at these 2 layers,
      # where s0 = sigma_f / E (4.334e-4) broke the sheet at 0.42 sigma_f. Eq. 18 from K_IC =
      # 115 kPa m^0.5 gives s0 = 1.29e-5 at this delta: the ice shatters (docs/ship.md, "load").
      flexural_strength: 2.96e6    # sigma_f [Pa] (Table 3)
      # The compressive limit as a stress, |s_c| = sigma_c / E: 4 sigma_f = 11.84 MPa, what these
      # scenes had as 4 s0 with s0 = sigma_f / E (the calibrated s0 must not move it;
      # no independent source for it yet: docs/ship.md, "The sheet's bending strength").
      compressive_strength: 11.84e6  # [Pa]
    regions:
      - {min: [0.0, -20.0, -0.8722], max: [40.0, 20.0, 0.1278]}
    boundary:                      # fixed outer edges (delta wide) except x = 0
      - {min: [38.5, -20.0, -0.8722], max: [40.0, 20.0, 0.1278], type: fixed}
      - {min: [0.0, -20.0, -0.8722], max: [40.0, -18.5, 0.1278], type: fixed}
      - {min: [0.0, 18.5, -0.8722], max: [40.0, 20.0, 0.1278], type: fixed}
    # eq. 19-21, level: floating equilibrium (z = 0); drag_coefficient (not in the paper): still
    # water slows broken-off particles (quadratic drag, C_d = 1 on a d x d face).
    water: {density: 1025, gravity: 9.81, drag_coefficient: 1.0}
    contact: {csh_factor: 5, friction: 0.15, radius_factor: 0.5}   # eq. 22-28, mu (Table 2)
    # Broken particles repel each other instead of passing through (Silling & Askari 2005;
    # modules/pd/src/short_range.hpp): the stable dt is that of 12 such contacts per particle.
    short_range: {coefficient: 15, distance_factor: 1.35, reference_fraction: 0.9}
    threads: 1                     # 12,800 particles
    energy: false                  # no strain-energy scalar (halves the step time here)
  hull:
    exec: floe-hull
    geometry: bow
    bow:                           # Table 2
      length: 166.0
      breadth: 22.6
      depth: 13.5
      bow_length: 29.6
      draft: 8.0
      stem_angle_deg: 20.0
      waterline_angle_deg: 24.0
      # 20 x 12 panels (1160 triangles) instead of the paper's ~300: the bow's quads are twisted
      # and split along different diagonals on the two sides, so with [10, 6] the starboard flank
      # at y = -0.75 m stands 0.26 m ahead of the port one (the contact radius is 0.25 m): a
      # lopsided first impact. [20, 12]: 0.016 m. docs/ship.md.
      divisions: [20, 12]
    start_position: [-0.6, 0.0, 0.0]   # stem on the waterline 0.6 m before the ice edge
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
  steps: 281000                    # 20.0 s at the auto dt 7.129e-5 s (0.8 x pd's 8.911e-5)
output:
  interval: 10
  fields: 14050                    # 20 snapshots
