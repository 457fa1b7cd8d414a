# The validation scene for the ice resistance (issue 12): the physics of ship_ice_steady.yaml
# (Table 2 bow at 3 kn into Table 3 ice 1 m thick; PD at dx = 0.5 m, delta = 3 dx, 2 layers,
# bonds at sigma_f, water drag, short-range forces between broken particles) where the bow breaks
# ice, inside a floating FEM far field as in the paper's model (configs/ship_ice.yaml), so that
# no clamped face is near the breaking zone:
# - PD: x in [0, 56] m (direction of motion, x = 0 the open ice edge), |y| < 20 m:
#   112 x 80 x 2 = 17,920 particles, plus 3 layers (delta) of embedded points in the first FEM ring.
# - FEM: 2 x 2 x 1 m hex8 (incompatible modes), floating (gravity, buoyancy at the floating draft
#   split as PD's eq. 19-21, Winkler k = rho_w g; docs/floating.md), out to x = 100 m and
#   |y| = 60 m, those faces fixed. The characteristic length of the floating sheet is
#   l_c = (E h^3 / (12 (1 - nu^2) rho_w g))^(1/4) = 15.7 m; the fixed faces are >= 47 m = 3 l_c
#   from the hull on the three sides it does not enter at the end of the run (stem at x = 45 m:
#   55 m to x = 100; hull half-breadth 11.3 m: 48.7 m to |y| = 60).
# - 29.6 s of sailing (412,500 steps at the auto dt 7.177e-5 s): the widest waterline section
#   (29.6 m aft of the stem) passes the ice edge at ~19.6 s, so the whole bow breadth is in the
#   ice for the last ~10 s (steady_window_s in summary.json, docs/ship.md).
# 55-66 minutes on this 2-core machine with 2 PD threads (docs/ship.md); a benchmark, not a CI test.
#   floe run configs/ship_ice_validation.yaml --out /tmp/validation
#   /usr/bin/python3 tools/plot_ice_load.py /tmp/validation
# Run-to-run scatter: the same with the sheet moved by 1e-6 m,
#   --set modules.pd.origin.2=-0.8721990: steady_ice_resistance_N +1.0 % (docs/ship.md).
scene: ship_ice_validation
modules:
  fem:
    exec: floe-fem
    analysis: dynamic
    element: hex8
    formulation: incompatible
    material: {E: 6.83e9, nu: 0.25, rho: 894}
    mesh:
      boxes:                       # around the PD region x in [0, 56], |y| < 20 (x = 0 open)
        - {origin: [0.0, -60.0, -0.8722], size: [100.0, 40.0, 1.0], divisions: [50, 20, 1]}
        - {origin: [0.0, 20.0, -0.8722], size: [100.0, 40.0, 1.0], divisions: [50, 20, 1]}
        - {origin: [56.0, -20.0, -0.8722], size: [44.0, 40.0, 1.0], divisions: [22, 20, 1]}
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
    # the first element ring next to the PD region (x in [56, 58] or |y| in [20, 22])
    interface: {box: {min: [-0.01, -22.01, -1.0], max: [58.01, 22.01, 0.2]}}
  pd:
    exec: floe-pd
    dimension: 3
    dx: 0.5                        # [m]
    horizon_factor: 3              # delta = 1.5 m
    origin: [0.0, 0.0, -0.8722]    # sites at origin + (i + 1/2) dx: 2 layers, floating about z = 0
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
      - {min: [0.0, -20.0, -0.8722], max: [56.0, 20.0, 0.1278]}
    embedded:                      # 3 layers (delta) in the first FEM ring
      - {min: [56.0, -21.5, -0.8722], max: [57.5, 21.5, 0.1278]}
      - {min: [0.0, -21.5, -0.8722], max: [56.0, -20.0, 0.1278]}
      - {min: [0.0, 20.0, -0.8722], max: [56.0, 21.5, 0.1278]}
    water: {density: 1025, gravity: 9.81, drag_coefficient: 1.0}   # eq. 19-21; drag (docs/ship.md)
    contact: {csh_factor: 5, friction: 0.15, radius_factor: 0.5}   # eq. 22-28, mu (Table 2)
    short_range: {coefficient: 15, distance_factor: 1.35, reference_fraction: 0.9}
    threads: 2
    energy: false                  # no strain-energy scalar (halves the step time)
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
      divisions: [20, 12]          # waterline within 0.010 m of the exact bow (docs/hull.md)
    start_position: [-0.6, 0.0, 0.0]   # stem on the waterline 0.6 m before the ice edge
    heading: [1.0, 0.0, 0.0]
    speed_knots: 3.0
    moment_reference: [0.0, 0.0, 0.0]
    # Lindqvist (1989) for this hull and ice (summary.json, `floe lindqvist`; docs/hull.md); the
    # thickness must equal the PD sheet's z extent (tests/unit/ship checks it).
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
  steps: 412500                    # 29.6 s at the auto dt 7.177e-5 s (0.8 x pd)
output:
  interval: 10
  fields: 41250                    # 10 snapshots
