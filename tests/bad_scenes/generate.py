# Regenerates tests/bad_scenes/*.yaml (python3 tests/bad_scenes/generate.py): each scene has `# expect: SUBSTRING` and, where the error
# names a line, `# line: N`.
import os, re
D = os.path.dirname(os.path.abspath(__file__))
os.makedirs(D, exist_ok=True)
PD = """modules:
  pd:
    exec: floe-pd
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
"""
FEM = """modules:
  fem:
    exec: floe-fem
    analysis: dynamic
    element: hex8
    material: {E: 1.0e9, nu: 0.25, rho: 900}
    mesh: {origin: [0, 0, 0], size: [8.0e-3, 2.0e-3, 2.0e-3], divisions: [8, 2, 2]}
    fixed: [{face: xmin, components: xyz}]
    forces: [{face: xmax, total: [0, 0, -0.1]}]
time:
  dt: auto
  steps: 10
output:
  interval: 5
"""
def rep(base, a, b):
    assert base.count(a) == 1, a
    return base.replace(a, b)
cases = {}
gaps = {}
def add(name, text, expect, needle=None, gap=None):
    assert name not in cases
    cases[name] = (text, expect, needle)
    if gap: gaps[name] = gap

# --- YAML syntax and structure
add('syntax_unclosed_flow', rep(PD, "thickness: 1.0e-3\n    material: {youngs_modulus: 1.0e9, density: 900, critical_stretch: 0.01}",
    "thickness: 1.0e-3\n    material: {youngs_modulus: 1.0e9, density: 900, critical_stretch: 0.01"), 'YAML syntax error')
add('syntax_bad_indent', rep(PD, "    dx: 1.0e-3\n", "    dx: 1.0e-3\n   horizon: 3\n"), 'YAML syntax error')
add('syntax_tab_indent', rep(PD, "    dx: 1.0e-3\n", "\tdx: 1.0e-3\n"), 'YAML syntax error')
# yaml-cpp accepts an unterminated quote at the end of the file: the rest of the file becomes the
# string, so the error is the first section found missing (still exit 1, naming the file).
add('syntax_unterminated_quote', rep(PD, "exec: floe-pd", 'exec: "floe-pd'), 'time.steps or time.end is required')
add('not_a_map', "- modules\n- time\n", 'a scene must be a YAML map')
add('empty_scene', "\n", 'a scene must be a YAML map')
add('binary_garbage', None, 'YAML syntax error')  # written below as bytes
add('no_modules', rep(PD, PD[:PD.index('exchanges')], "modules: {}\n"), 'a scene needs at least one module')
add('module_name_with_dot', rep(PD, "  pd:\n", "  pd.ice:\n"), "may not contain '/', '.' or spaces", 'pd.ice:')
add('modules_is_list', rep(FEM, FEM[:FEM.index('time:')], "modules: [floe-fem]\n"), 'modules: must be a map', 'modules:')
add('complex_key_modules', "modules:\n  ? [a, b]\n  : {exec: floe-pd}\ntime: {steps: 1}\n", 'modules: a key must be a plain name, got a list', 'modules:')
add('complex_key_in_module', rep(PD, "    dx: 1.0e-3\n", "    dx: 1.0e-3\n    ? {x: 1}\n    : 2\n"), 'modules.pd: a key must be a plain name, got a map', '  pd:')
# --- unknown keys
add('unknown_top_key', PD + "outputs: {interval: 1}\n", 'outputs: unknown key', 'outputs:')
add('unknown_pd_key', rep(PD, "    dx: 1.0e-3\n", "    dx: 1.0e-3\n    dxx: 2.0e-3\n"), 'modules.pd.dxx: unknown key', 'dxx:')
add('unknown_fem_material_key', rep(FEM, "rho: 900}", "rho: 900, G: 4.0e8}"), 'modules.fem.material.G: unknown key', 'material:')
add('unknown_time_key', rep(PD, "  steps: 10\n", "  steps: 10\n  stpes: 20\n"), 'time.stpes: unknown key', 'stpes:')
add('unknown_guard_key', rep(PD, "    dx: 1.0e-3\n", "    dx: 1.0e-3\n    guard: {energy_grow: 5}\n"), 'modules.pd.guard.energy_grow: unknown key', 'guard:')
add('missing_required_dx', rep(PD, "    dx: 1.0e-3\n", ""), 'modules.pd.dx: required key is missing')
# --- wrong types
add('pd_dx_string', rep(PD, "dx: 1.0e-3", "dx: small"), 'modules.pd.dx: must be a number', 'dx: small')
add('pd_dimension_float', rep(PD, "dimension: 2", "dimension: 2.5"), 'modules.pd.dimension: must be an integer', 'dimension:')
add('pd_region_scalar', rep(PD, "      - {min: [0, 0], max: [0.01, 0.01]}\n", "      - 0.01\n"), 'modules.pd.regions.0', None)
add('fem_divisions_string', rep(FEM, "divisions: [8, 2, 2]", "divisions: eight"), 'modules.fem.mesh.divisions', 'mesh:')
add('time_force_dt_word', rep(PD, "  steps: 10\n", "  steps: 10\n  force_dt: perhaps\n"), 'time.force_dt: must be', 'force_dt:')
add('fem_element_unknown', rep(FEM, "element: hex8", "element: tet4"), 'modules.fem.element: must be one of', 'element:')
add('pd_crushing_failure_without_pressure', rep(PD, "    dx: 1.0e-3\n", "    dx: 1.0e-3\n    contact: {crushing_failure: contact}\n"),
    "modules.pd.contact.crushing_failure: 'contact' needs a crushing_pressure > 0", 'contact:')
# --- zero, negative, NaN, Inf
add('pd_dx_zero', rep(PD, "dx: 1.0e-3", "dx: 0"), 'modules.pd.dx: must be > 0', 'dx: 0')
add('pd_dx_negative', rep(PD, "dx: 1.0e-3", "dx: -1.0e-3"), 'modules.pd.dx: must be > 0', 'dx: -')
add('pd_dx_nan', rep(PD, "dx: 1.0e-3", "dx: .nan"), 'modules.pd.dx: must be a finite number', 'dx: .nan')
add('pd_modulus_inf', rep(PD, "youngs_modulus: 1.0e9", "youngs_modulus: .inf"), 'modules.pd.material.youngs_modulus: must be a finite number', 'material:')
add('pd_region_nan', rep(PD, "{min: [0, 0], max: [0.01, 0.01]}", "{min: [.nan, 0], max: [0.01, 0.01]}"), 'modules.pd.regions.0.min', '.nan')
add('pd_thickness_negative', rep(PD, "thickness: 1.0e-3", "thickness: -1"), 'modules.pd.thickness: must be > 0', 'thickness:')
add('pd_density_zero', rep(PD, "density: 900", "density: 0"), 'modules.pd.material.density: must be > 0', 'material:')
add('fem_size_negative', rep(FEM, "size: [8.0e-3, 2.0e-3, 2.0e-3]", "size: [8.0e-3, -2.0e-3, 2.0e-3]"), 'modules.fem.mesh.size', 'mesh:')
add('fem_size_zero', rep(FEM, "size: [8.0e-3, 2.0e-3, 2.0e-3]", "size: [8.0e-3, 0, 2.0e-3]"), 'needs size > 0 and divisions >= 1 along y', 'mesh:')
add('fem_divisions_zero', rep(FEM, "divisions: [8, 2, 2]", "divisions: [8, 0, 2]"), 'needs size > 0 and divisions >= 1 along y', 'mesh:')
add('fem_divisions_fraction', rep(FEM, "divisions: [8, 2, 2]", "divisions: [8, 2.5, 2]"), 'modules.fem.mesh.divisions: must be whole numbers', 'mesh:')
add('fem_nu_half', rep(FEM, "nu: 0.25", "nu: 0.5"), 'modules.fem.material.nu: must be', 'material:')
add('fem_E_nan', rep(FEM, "E: 1.0e9", "E: .NaN"), 'modules.fem.material.E: must be a finite number', 'material:')
add('time_dt_negative', rep(PD, "dt: auto", "dt: -1.0e-8"), 'time.dt: must be > 0', 'dt: -')
add('time_dt_nan', rep(PD, "dt: auto", "dt: .nan"), 'time.dt: must be a finite number', 'dt: .nan')
add('time_steps_negative', rep(PD, "steps: 10", "steps: -10"), 'time.steps: must be in', 'steps: -')
add('time_safety_above_one', rep(PD, "  steps: 10\n", "  steps: 10\n  safety: 1.5\n"), 'time.safety: must be', 'safety:')
add('time_steps_and_end', rep(PD, "  steps: 10\n", "  steps: 10\n  end: 1.0e-6\n"), 'give either time.steps or time.end', 'end:')
add('time_no_length', rep(PD, "  steps: 10\n", ""), 'time.steps or time.end is required')
# Found by fuzz_scene: a nested list among the stop_when scalar names threw past every handler.
add('time_stop_when_nested_list', rep(PD, "  steps: 10\n", "  steps: 10\n  stop_when: {scalar: [pd.a, [0.01, 0.001]], below: 1.0e-6}\n"),
    'a list of scalar names, each a plain name', 'stop_when:')
add('output_interval_zero', rep(PD, "interval: 5", "interval: 0"), 'output.interval: must be in', 'interval:')
add('health_timeout_zero', PD + "health: {timeout_s: 0}\n", 'health.timeout_s: must be > 0', 'health:')
add('health_retries_negative', PD + "health: {retries: -1}\n", 'health.retries: must be in', 'health:')
add('health_retries_float', PD + "health: {retries: 1.5}\n", 'health.retries', 'health:')
add('health_unknown_key', PD + "health: {retry: 3}\n", 'retry', 'health:')
# --- physics and geometry inconsistencies
add('pd_dimension_four', rep(PD, "dimension: 2", "dimension: 4"), 'modules.pd.dimension: must be in', 'dimension:')
add('pd_poisson_not_pmb', rep(PD, "density: 900,", "density: 900, poissons_ratio: 0.2,"), 'bond-based PMB fixes nu', 'material:')
add('pd_two_fracture_criteria', rep(PD, "critical_stretch: 0.01}", "critical_stretch: 0.01, fracture_energy: 100}"), 'give one of critical_stretch, fracture_energy, fracture_toughness', 'material:')
add('pd_horizon_too_large', rep(PD, "horizon_factor: 3", "horizon_factor: 10"), 'modules.pd.horizon_factor: must be [1, 6]', 'horizon_factor:')
add('pd_region_inverted', rep(PD, "{min: [0, 0], max: [0.01, 0.01]}", "{min: [0.01, 0], max: [0, 0.01]}"), 'modules.pd.regions.0.max: must not be below min', '{min: [0.01')
add('pd_region_wrong_dimension', rep(PD, "{min: [0, 0], max: [0.01, 0.01]}", "{min: [0, 0, 0], max: [0.01, 0.01, 0.01]}"), 'modules.pd.regions.0.min: needs 2 numbers', '{min: [0, 0, 0]')
add('pd_region_smaller_than_dx', rep(PD, "{min: [0, 0], max: [0.01, 0.01]}", "{min: [0, 0], max: [0.01, 0.0004]}"), 'modules.pd.regions.0: the box holds no lattice site along y', '{min: [0, 0], max: [0.01, 0.0004]}')
add('pd_boundary_outside', rep(PD, "{min: [0, 0], max: [0.01, 0.001], type: fixed}", "{min: [0.5, 0.5], max: [0.6, 0.6], type: fixed}"), 'modules.pd.boundary.0: the box does not overlap the particles of any region', '[0.5, 0.5]')
add('pd_boundary_type', rep(PD, "type: fixed", "type: clamped"), 'modules.pd.boundary.0.type: must be one of', 'type: clamped')
add('pd_boundary_components', rep(PD, "type: fixed}", "type: fixed, components: xz}"), 'modules.pd.boundary.0.components: letters x, y only', 'components:')
add('pd_velocity_without_value', rep(PD, "type: fixed}", "type: velocity}"), 'modules.pd.boundary.0.value: required key is missing', 'type: velocity')
add('pd_memory_3d_box', rep(rep(rep(rep(PD, "dimension: 2", "dimension: 3"), "    thickness: 1.0e-3\n", ""),
    "{min: [0, 0], max: [0.01, 0.01]}", "{min: [0, 0, 0], max: [1.5, 1.5, 1.5]}"),
    "{min: [0, 0], max: [0.01, 0.001], type: fixed}", "{min: [0, 0, 0], max: [1, 1, 0.001], type: fixed}"),
    'needs about', 'dx: 1.0e-3')
add('pd_1e12_particles', rep(rep(rep(rep(rep(PD, "dimension: 2", "dimension: 3"), "    thickness: 1.0e-3\n", ""),
    "{min: [0, 0], max: [0.01, 0.01]}", "{min: [0, 0, 0], max: [1.0e4, 1.0e4, 1.0e4]}"),
    "{min: [0, 0], max: [0.01, 0.001], type: fixed}", "{min: [0, 0, 0], max: [1, 1, 1], type: fixed}"), "dx: 1.0e-3", "dx: 1.0"),
    'more than the 2^32 sites', 'dx: 1.0')
add('pd_memory_2d_fine', rep(rep(PD, "dx: 1.0e-3", "dx: 1.0e-7"), "{min: [0, 0], max: [0.01, 0.001], type: fixed}", "{min: [0, 0], max: [0.01, 1.0e-6], type: fixed}"), 'of memory', 'dx: 1.0e-7')
add('fem_memory_huge', rep(FEM, "divisions: [8, 2, 2]", "divisions: [1000000, 1000000, 1000]"), 'GB of memory; this machine has', 'mesh:')
add('fem_fixed_box_outside', rep(FEM, "fixed: [{face: xmin, components: xyz}]", "fixed: [{box: {min: [1, 1, 1], max: [2, 2, 2]}, components: xyz}]"), 'modules.fem.fixed.0.box: does not overlap the mesh', 'fixed:')
add('fem_thickness_on_hex8', rep(FEM, "element: hex8", "element: hex8\n    thickness: 0.1"), 'modules.fem.thickness: only for element: quad4', 'thickness:')
add('fem_face_unknown', rep(FEM, "face: xmin", "face: left"), 'modules.fem.fixed.0.face: must be one of', 'fixed:')
add('fem_force_value_and_total', rep(FEM, "total: [0, 0, -0.1]", "total: [0, 0, -0.1], value: [0, 0, 1]"), 'give exactly one of value and total', 'forces:')
add('fem_box_min_above_max', rep(FEM, "fixed: [{face: xmin, components: xyz}]", "fixed: [{box: {min: [0, 0, 1], max: [1, 1, 0]}, components: xyz}]"), 'must not be below min', 'fixed:')
# --- modules and exchanges
add('exec_not_found', rep(PD, "exec: floe-pd", "exec: floe-pdd"), "modules.pd.exec: executable 'floe-pdd' not found", 'exec:')
add('exec_missing', rep(PD, "    exec: floe-pd\n", ""), 'modules.pd.exec: required key is missing')
add('exchange_bad_ref', rep(PD, "exchanges: []", "exchanges:\n  - {from: pd.force, to: fem/interface.force}"), 'must be INSTANCE/MESH.FIELD', 'from: pd.force')
add('exchange_no_instance', rep(PD, "exchanges: []", "exchanges:\n  - {from: pd/embedded.force, to: fem/interface.force}"), "no module instance named 'fem'", 'from: pd/')
add('exchange_no_mesh', rep(PD, "exchanges: []", "exchanges:\n  - {from: pd/surface.force, to: pd2/embedded.displacement}") .replace("exchanges:", PD[PD.index('  pd:'):PD.index('exchanges')].replace('  pd:', '  pd2:') + "exchanges:", 1), "has no mesh 'surface'", None)
add('exchange_same_instance', rep(PD, "exchanges: []", "exchanges:\n  - {from: pd/embedded.force, to: pd/embedded.displacement}"), 'an exchange connects two different module instances', 'from: pd/')
add('exchange_bad_mapping', FEM.replace("time:", "exchanges:\n  - {from: fem/interface.displacement, to: pd/embedded.displacement, mapping: splines}\ntime:").replace("modules:\n", "modules:\n" + PD[PD.index('  pd:'):PD.index('exchanges')], 1), 'exchanges.0.mapping: must be one of', 'mapping: splines')
add('connect_plain_tcp_everywhere', rep(PD, "exec: floe-pd", "exec: floe-pd\n    connect: tcp://0.0.0.0:5599"), "modules.pd.connect: plain tcp on a non-loopback address", 'connect:')
add('connect_keys_missing_dir', rep(PD, "exec: floe-pd", "exec: floe-pd\n    connect: tcp://0.0.0.0:5599\n    keys: no_such_key_dir"), "modules.pd.keys: 'no_such_key_dir' is not a directory", 'keys:')
# (dt above the stable limit needs setup(), which `floe check` does not run: test_stiff.cpp covers it.)
# --- file references (the hull's STL; paths are relative to the working directory: the test runs
# floe in tests/bad_scenes)
HULL = """modules:
  hull:
    exec: floe-hull
    geometry: stl
    stl: {file: no_such_hull.stl, units: m}
    speed_knots: 3.0
exchanges: []
time:
  dt: 0.01
  steps: 10
"""
add('hull_stl_missing', HULL, 'STL file no_such_hull.stl cannot be opened', 'stl:')
add('hull_stl_corrupt', rep(HULL, "no_such_hull.stl", "corrupt_hull.stl"), 'STL file corrupt_hull.stl: facet 0: bad vertex line', 'stl:')

for name, (text, expect, needle) in sorted(cases.items()):
    path = os.path.join(D, name + '.yaml')
    if text is None:
        with open(path, 'wb') as f:
            f.write(b'# expect: ' + expect.encode() + b'\n' + bytes(range(256)) * 4)
        continue
    header = '# expect: ' + expect + '\n'
    line = None
    if needle:
        lines = text.split('\n')
        hits = [i for i, l in enumerate(lines) if needle in l]
        assert len(hits) >= 1, (name, needle)
        line = hits[0] + 1 + 2  # two header lines
        header += '# line: %d\n' % line
    else:
        header += '# line: none\n'
    if name in gaps:
        header += '# gap: ' + gaps[name] + '\n'
    open(path, 'w').write(header + text)
# A corrupt STL: an ASCII header that promises a solid, then garbage.
with open(os.path.join(D, 'corrupt_hull.stl'), 'wb') as f:
    f.write(b'solid hull\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0 nan\n' + bytes(range(256)))
print(len(cases))
