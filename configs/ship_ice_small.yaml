# The README's default ship-ice scene: the paper's Section 5 physics (Table 2 bow at 3 kn into
# Table 3 level ice, 1 m thick) on a small, coarse PD sheet (30 x 20 m, dx = 0.5 m, delta = 3 dx,
# 2 particle layers through the thickness), PD only (no FEM far field), bonds failing at the
# Table 3 bending strength of the sheet (flexural_strength, not eq. 18: see below). docs/ship.md.
#   floe run configs/ship_ice_small.yaml --out /tmp/ship
#   /usr/bin/python3 tools/plot_ice_load.py /tmp/ship
# Frame: x = direction of motion, z up, still-water level z = 0. The sheet floats at its
# equilibrium: rho_i/rho_w h = 0.8722 m below the waterline, 0.1278 m above it (water.level
# omitted: computed so). Edges fixed (a delta-wide layer) except x = 0, the edge the ship enters.
scene: ship_ice_small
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
      - {min: [0.0, -10.0, -0.8722], max: [30.0, 10.0, 0.1278]}
    boundary:                      # fixed outer edges (delta wide) except x = 0
      - {min: [28.5, -10.0, -0.8722], max: [30.0, 10.0, 0.1278], type: fixed}
      - {min: [0.0, -10.0, -0.8722], max: [30.0, -8.5, 0.1278], type: fixed}
      - {min: [0.0, 8.5, -0.8722], max: [30.0, 10.0, 0.1278], type: fixed}
    # eq. 19-21, level: floating equilibrium (z = 0); drag_coefficient (not in the paper): still
    # water slows broken-off particles (quadratic drag, C_d = 1 on a d x d face).
    water: {density: 1025, gravity: 9.81, drag_coefficient: 1.0}
    contact: {csh_factor: 5, friction: 0.15, radius_factor: 0.5}   # eq. 22-28, mu (Table 2)
    # Broken particles repel each other instead of passing through (Silling & Askari 2005;
    # modules/pd/src/short_range.hpp): the stable dt is that of 12 such contacts per particle.
    short_range: {coefficient: 15, distance_factor: 1.35, reference_fraction: 0.9}
    threads: 1                     # 4800 particles: one thread is faster than two on the shared 2-core machine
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
      # 20 x 12 panels (1062 triangles) instead of the paper's ~300: the faceted waterline is
      # within 0.010 m of the exact bow, against 0.083 m with [10, 6] (the contact radius is
      # 0.25 m). Both are mirror-symmetric (port and starboard facets mirror each other).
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
  steps: 84200                     # 6.0 s at the auto dt 7.129e-5 s (0.8 x pd's 8.911e-5)
output:
  interval: 10
  fields: 5000
