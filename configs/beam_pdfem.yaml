# The paper's coupled cantilever (Liu, Xue & Lu 2023, Section 4.1, Fig. 4, Table 1):
# 8 x 2 x 2 mm, E = 1 GPa, nu = 0.25, rho = 900 kg/m^3, clamped at x = 0, F = 0.64 N in -z at
# the free end. FEM (16 hexahedra of 1 mm, 4 x 2 x 2) on the clamped half x in [0, 4] mm, PD
# (16 x 8 x 8 particles, dx = 0.25 mm, delta = 3 dx) on the loaded half x in [4, 8] mm (PD
# where a crack could form: at the load; the clamped half is plain elastic). The 4 FEM
# elements at x in [3, 4] mm are the interface elements; they hold 3 layers of embedded PD
# points (x = 3.375, 3.625, 3.875 mm), which move with the FEM (eq. 9, cell-interpolation) and
# send the bond forces of the real PD particles back to the FEM nodes (eq. 6, the exact
# transpose). Quasi-static: adaptive dynamic relaxation in both modules with one global
# damping coefficient (sum:adr_num / sum:adr_den), stopped when both relative residuals are
# below time.stop_when.below. docs/coupling.md has the numbers.
#   floe run configs/beam_pdfem.yaml --out /tmp/beam_pdfem
#   ... --set modules.fem.exec=floe-fem-implicit      (reference FEM solver, same keys)
# Results (summary.json): tip_deflection_m (PD probe, centre line of the free end),
# coupling_force_N (z-force the PD side puts on the FEM across the interface).
scene: beam_pdfem
modules:
  fem:
    exec: floe-fem
    analysis: dynamic
    damping: {type: mass, alpha: 5.6e4}
    element: hex8
    formulation: incompatible
    material: {E: 1.0e9, nu: 0.25, rho: 900}
    mesh: {origin: [0, 0, 0], size: [4.0e-3, 2.0e-3, 2.0e-3], divisions: [4, 2, 2]}
    fixed: [{face: xmin, components: xyz}]
    # Relaxation: mass-proportional damping near critical for the first bending mode
    # (2 omega_1 = 6.4e4 1/s) with "dynamic" analysis, so that floe-fem (central difference)
    # and floe-fem-implicit (Newmark) relax the same way; PD uses ADR (solver: adr). The
    # implicit module's `analysis: static` (re-solving K u = f each step with the PD forces)
    # diverges in this staggered loop (docs/coupling.md).
    interface: {box: {min: [3.0e-3, 0, 0], max: [4.0e-3, 2.0e-3, 2.0e-3]}}
  pd:
    exec: floe-pd
    dimension: 3
    dx: 2.5e-4
    horizon_factor: 3
    origin: [0, 0, 0]
    material: {youngs_modulus: 1.0e9, poissons_ratio: 0.25, density: 900}
    surface_correction: true
    # Bonds between a real and an embedded particle at half stiffness: the real particle's half
    # of the bond energy only, since the FEM already carries the material around the embedded
    # points. 1.0 (full bonds, the paper's scheme) counts that half twice: tip -6.2 % (stiff)
    # instead of +0.6 % (docs/coupling.md).
    embedded_bond_weight: 0.5
    regions: [{min: [4.0e-3, 0, 0], max: [8.0e-3, 2.0e-3, 2.0e-3]}]
    # 3 layers (= delta), the paper's. The PD surface correction reads the back face of this zone
    # as a free surface; 6 layers (2 delta, x from 2.5 mm, interface elements from 2 mm) avoid
    # that: -1.15 % instead of +0.58 % here, +2.1 % instead of +5.8 % at dx = 0.5 mm (docs/coupling.md).
    embedded: [{min: [3.25e-3, 0, 0], max: [4.0e-3, 2.0e-3, 2.0e-3]}]
    # 0.64 N on the last particle layer (64 particles of dx^3 = 1e-9 m^3): -6.4e8 N/m^3.
    body_force: [{min: [7.75e-3, 0, 0], max: [8.0e-3, 2.0e-3, 2.0e-3], value: [0, 0, -6.4e8]}]
    # tip_deflection_m: u_z of the 4 particles nearest the centre line in the last layer
    # (x = 7.875 mm), extrapolated linearly to the free face x = 8 mm with the layer before it
    # (the FEM reference reads u_z at the centre of the free face).
    probe: {min: [7.75e-3, 0.85e-3, 0.85e-3], max: [8.0e-3, 1.15e-3, 1.15e-3], component: z, extrapolate_x: 8.0e-3}
    solver: adr
    energy: false
exchanges:
  - from: fem/interface.displacement
    to: pd/embedded.displacement
    mapping: cell-interpolation
  - from: pd/embedded.force
    to: fem/interface.force
    # The exact transpose of eq. 9 (total force and virtual work kept). `projection` instead: the
    # paper's eq. 6 as written, each force to the face x = 4 mm it projects onto (total force
    # kept, virtual work not): tip +4.0 % instead of +0.6 % (docs/coupling.md).
    mapping: cell-interpolation
    report: {name: coupling_force_N, component: z}   # total z-force received by the FEM nodes
time:
  dt: auto
  safety: 0.9
  steps: 50000
  # Both relative residuals (FEM: free dofs incl. coupling forces; PD: real particles incl.
  # the body force) below 1e-6.
  stop_when: {scalar: [fem.relative_residual, pd.relative_residual], below: 1.0e-6, min_steps: 10}
output:
  interval: 100
  fields: 0
