#include "pd_module.hpp"

#include "floe/checkpoint.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace floe::pd {

namespace {

// A {min, max} box (floe::readAxisBox: the reader every module shares).
Box readBox(const floe::Params& p, int dim) {
  const floe::AxisBox b = floe::readAxisBox(p, dim);
  Box box;
  box.lo = b.min;
  box.hi = b.max;
  return box;
}


std::vector<Box> readBoxes(const floe::Params& p, const std::string& key, int dim) {
  std::vector<Box> out;
  for (const auto& item : p.list(key)) {
    out.push_back(readBox(item, dim));
    item.finish();
  }
  return out;
}

// `components` as the bit mask of the boundary (floe::readComponents: the shared reader).
unsigned readComponents(const floe::Params& p, int dim) {
  const auto c = floe::readComponents(p, "components", dim);
  return (c[0] ? 1u : 0u) | (c[1] ? 2u : 0u) | (c[2] ? 4u : 0u);
}

// Lattice sites of a box along axis d, as Model::build counts them (double: no overflow).
double sitesAlong(const Box& b, const Config& c, int d, double* first = nullptr) {
  const double tol = 1e-9;
  const double a = std::ceil((b.lo[d] - c.origin[d]) / c.dx - 0.5 - tol);
  const double z = std::floor((b.hi[d] - c.origin[d]) / c.dx - 0.5 + tol);
  if (first) *first = a;
  return std::isfinite(a) && std::isfinite(z) && z >= a ? z - a + 1 : 0.0;
}

double physicalMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

std::string fmtNum(double v) { return fmt::format("{:.6g}", v); }

std::string gigabytes(double bytes) { return fmt::format("{:.3g} GB", bytes / 1e9); }

// Geometry checks that need no allocation: every particle box holds a lattice site, every
// boundary box selects particles of some region, and the lattice fits in this machine's memory
// (refused here, before setup() allocates anything).
void checkSizes(const floe::Params& p, const Config& c) {
  const int dim = c.dimension;
  auto check = [&](const std::vector<Box>& boxes, const std::string& key) {
    for (std::size_t i = 0; i < boxes.size(); ++i)
      for (int d = 0; d < dim; ++d)
        if (sitesAlong(boxes[i], c, d) < 1)
          p.fail(key + "." + std::to_string(i),
                 std::string("the box holds no lattice site along ") + char('x' + d) + " (sites at origin + (i + 1/2) dx, dx = " +
                     fmtNum(c.dx) + " m)");
  };
  check(c.regions, "regions");
  check(c.embedded, "embedded");
  for (std::size_t i = 0; i < c.boundary.size(); ++i) {
    bool any = false;
    for (const auto& r : c.regions) {
      Box x;
      for (int d = 0; d < 3; ++d) {
        x.lo[d] = std::max(r.lo[d], c.boundary[i].box.lo[d]);
        x.hi[d] = std::min(r.hi[d], c.boundary[i].box.hi[d]);
      }
      bool ok = true;
      for (int d = 0; d < dim; ++d) ok = ok && x.hi[d] >= x.lo[d] - 1e-9 * c.dx && sitesAlong(x, c, d) >= 1;
      any = any || ok;
    }
    if (!any) p.fail("boundary." + std::to_string(i), "the box does not overlap the particles of any region");
  }
  // The padded lattice (x fastest) covers the bounding box of all particle boxes.
  double sites = 1;
  const double pad = std::floor(c.horizon_factor + 1e-9);
  for (int d = 0; d < dim; ++d) {
    double lo = 0, hi = 0;
    bool first = true;
    for (const auto* list : {&c.regions, &c.embedded})
      for (const auto& b : *list) {
        double a = 0;
        const double n = sitesAlong(b, c, d, &a);
        if (n < 1) continue;
        lo = first ? a : std::min(lo, a);
        hi = first ? a + n - 1 : std::max(hi, a + n - 1);
        first = false;
      }
    sites *= hi - lo + 1 + 2 * pad;
  }
  // Bytes per lattice site: bond bits, u/v/f, surface-correction factors (and their copy while
  // they are computed), damage reference, flags, ADR arrays, particle index.
  const double stencil = dim == 3 ? 4.19 * std::pow(c.horizon_factor + 1, 3) : 3.15 * std::pow(c.horizon_factor + 1, 2);
  const double words = std::ceil(stencil / 64);
  const double per_site = 8 * words + 9 * 8 + (c.surface_correction ? 6 * 8 : 0) + 8 + 3 + (c.adr ? 4 * 8 : 0) + 4;
  const double bytes = sites * per_site;
  const double mem = physicalMemoryBytes();
  const std::string n = fmt::format("{:.3g}", sites);
  const std::string over = sites >= 4294967296.0 ? " (and more than the 2^32 sites a lattice may have)" : "";
  if (mem > 0 && bytes > 0.8 * mem)
    p.fail("dx", std::string("the particle lattice would have ") + n + " sites and needs about " + gigabytes(bytes) +
                     " of memory; this machine has " + gigabytes(mem) + over + ": use a larger dx or smaller regions");
  if (!over.empty())
    p.fail("dx", std::string("the particle lattice would have ") + n + " sites (about " + gigabytes(bytes) +
                     " of memory); at most 2^32 sites: use a larger dx or smaller regions");
}

}  // namespace

Config parseConfig(const floe::Params& p) {
  Config c;
  c.dimension = static_cast<int>(p.integer("dimension", 2, 3));
  const int dim = c.dimension;
  c.dx = p.number("dx", floe::Range::positive());
  c.horizon_factor = p.number("horizon_factor", 3.0, floe::Range::closed(1.0, 6.0));
  if (dim == 2) c.thickness = p.number("thickness", floe::Range::positive());
  if (p.has("origin")) c.origin = floe::readVector(p, "origin", dim);

  const auto m = p.child("material");
  c.youngs_modulus = m.number("youngs_modulus", floe::Range::positive());
  const double nu_pmb = dim == 3 ? 0.25 : 1.0 / 3.0;
  c.poissons_ratio = m.number("poissons_ratio", nu_pmb, floe::Range::closed(0.0, 0.49));
  if (std::abs(c.poissons_ratio - nu_pmb) > 0.01)
    m.fail("poissons_ratio", std::string("bond-based PMB fixes nu = ") + (dim == 3 ? "1/4 in 3D" : "1/3 in 2D plane stress"));
  c.density = m.number("density", floe::Range::positive());
  const double delta = c.horizon_factor * c.dx;
  const int given = int(m.has("critical_stretch")) + int(m.has("fracture_energy")) + int(m.has("fracture_toughness")) +
                    int(m.has("flexural_strength"));
  if (given > 1)
    m.fail("critical_stretch", "give one of critical_stretch, fracture_energy, fracture_toughness, flexural_strength");
  // s0 such that the lattice sheet's first bond fails at the bending moment sigma_f h^2 / 6
  // (the flexural strength as a beam test defines it); set after the build (PdModule::setup).
  if (m.has("flexural_strength")) {
    if (dim != 3) m.fail("flexural_strength", "needs dimension 3 (a sheet in bending)");
    c.flexural_strength = m.number("flexural_strength", floe::Range::positive());
  }
  if (m.has("critical_stretch")) c.critical_stretch = m.number("critical_stretch", floe::Range::positive());
  if (m.has("fracture_energy"))
    c.critical_stretch = Pmb::criticalStretchFromG0(dim, m.number("fracture_energy", floe::Range::positive()), c.youngs_modulus, delta);
  if (m.has("fracture_toughness"))
    c.critical_stretch = Pmb::criticalStretchFromKIC(dim, m.number("fracture_toughness", floe::Range::positive()), c.youngs_modulus, delta);
  if (m.has("compressive_factor") && m.has("compressive_strength"))
    m.fail("compressive_strength", "give one of compressive_factor, compressive_strength");
  if (m.has("compressive_factor")) {
    c.compressive_factor = m.number("compressive_factor", floe::Range::positive());
    if (!given) m.fail("compressive_factor", "needs a tensile critical stretch");
  }
  // The compressive limit as a stress, |s_c| = sigma_c / E: in-plane compression stretches every
  // bond of a sheet by the strain, whatever its layer count, so it does not follow a calibrated s0.
  if (m.has("compressive_strength")) {
    c.compressive_strength = m.number("compressive_strength", floe::Range::positive());
    if (!given) m.fail("compressive_strength", "needs a tensile critical stretch");
  }
  m.finish();

  c.surface_correction = p.boolean("surface_correction", true);
  // Edge partial volumes: moment matching (default) or Madenci & Oterkus' linear beta (LAMMPS peri/pmb).
  c.partial_volume_moments = p.choice("partial_volume", "moments", {"moments", "linear"}) == "moments";
  c.embedded_bond_weight = p.number("embedded_bond_weight", 1.0, floe::Range::closed(0.5, 1.0));
  c.regions = readBoxes(p, "regions", dim);
  if (c.regions.empty()) p.fail("regions", "at least one box {min, max} of particles");
  c.holes = readBoxes(p, "holes", dim);
  c.embedded = readBoxes(p, "embedded", dim);
  for (const auto& item : p.list("precracks")) {
    if (dim == 2) {
      const auto a = item.numbers("from", 2), b = item.numbers("to", 2);
      c.crack_segments.push_back({a[0], a[1], b[0], b[1]});
    } else {
      CrackPlane pl;
      pl.origin = floe::readVector(item, "origin", 3);
      pl.a = floe::readVector(item, "a", 3);
      pl.b = floe::readVector(item, "b", 3);
      c.crack_planes.push_back(pl);
    }
    item.finish();
  }
  for (const auto& item : p.list("boundary")) {
    BoundaryRegion r;
    r.box = readBox(item, dim);
    const std::string type = item.choice("type", {"fixed", "velocity", "displacement"});
    r.type = type == "fixed" ? BcType::Fixed : type == "velocity" ? BcType::Velocity : BcType::Displacement;
    if (r.type != BcType::Fixed) r.value = floe::readVector(item, "value", dim);
    r.components = readComponents(item, dim);
    c.boundary.push_back(r);
    item.finish();
  }
  for (const std::string key : {"body_force", "initial_velocity"}) {
    for (const auto& item : p.list(key)) {
      VectorRegion r;
      r.box = readBox(item, dim);
      r.value = floe::readVector(item, "value", dim);
      (key == "body_force" ? c.body_force : c.initial_velocity).push_back(r);
      item.finish();
    }
  }
  c.adr = p.choice("solver", "explicit", {"explicit", "adr"}) == "adr";
  c.energy = p.boolean("energy", true);
  // Bond arithmetic in float, state and sums in double (docs/performance.md: error and speed).
  c.mixed_precision = p.choice("precision", "double", {"double", "mixed"}) == "mixed";
  return c;
}

floe::Description PdModule::describe() const {
  floe::Description d;
  d.kind = "pd";
  d.summary = "bond-based PMB peridynamics (2D plane stress / 3D), fracture, ADR";
  floe::MeshDecl mesh;
  mesh.name = "embedded";
  mesh.fields.push_back({"displacement", 3, false, floe::FieldTiming::State, false, "m"});
  mesh.fields.push_back({"force", 3, true, floe::FieldTiming::Response, true, "N"});
  d.meshes.push_back(mesh);
  // The hull surface for contact (adopted: points and triangles of the mesh that feeds it).
  floe::MeshDecl hull;
  hull.name = "hull";
  hull.adopted = true;
  hull.fields.push_back({"position", 3, false, floe::FieldTiming::State, false, "m"});
  hull.fields.push_back({"force", 3, true, floe::FieldTiming::Response, true, "N"});
  d.meshes.push_back(hull);
  d.results = {"crack_tip_left_m", "crack_tip_right_m", "crack_length_m", "broken_bonds", "max_damage", "particles", "tip_deflection_m",
               "floe_count", "floe_median_length_m", "breaking_length_m",
               "critical_stretch", "sheet_bending_stiffness_ratio", "sheet_flexural_strength_Pa",
               "water_level_m", "contact_max_candidates", "contact_max_pair_force_N", "contact_particles_total",
               "contact_max_crushing_area_m2", "contact_crushed_particles",
               "short_range_max_pairs", "short_range_max_pair_force_N", "short_range_max_contacts_per_particle",
               "water_flow_max_iterations", "water_flow_max_pressure_Pa", "water_flow_grid_cells",
               "force_wall_s", "update_wall_s", "short_range_wall_s", "contact_wall_s", "water_flow_wall_s", "guard_wall_s"};
  return d;
}

void PdModule::configure(const floe::Params& params) {
  cfg_ = parseConfig(params);
  if (params.has("crack_tip")) {
    const auto t = params.child("crack_tip");
    tips_.line_y = t.number("line_y", 0.0);
    tips_.band = t.number("band", -1.0);
    tips_.threshold = t.number("damage_threshold", 0.35, floe::Range::closed(0.0, 1.0));
    t.finish();
  }
  if (params.has("probe")) {
    const auto t = params.child("probe");
    probe_.on = true;
    probe_.box = readBox(t, cfg_.dimension);
    const std::string c = t.choice("component", "z", {"x", "y", "z"});
    probe_.component = c == "x" ? 0 : c == "y" ? 1 : 2;
    if (probe_.component >= cfg_.dimension) t.fail("component", "z in a 2D model");
    if (t.has("extrapolate_x")) {
      probe_.extrapolate = true;
      probe_.face_x = t.number("extrapolate_x");
    }
    t.finish();
  }
  threads_ = static_cast<int>(params.integer("threads", 0, 0, 1024));
  if (params.has("water")) {
    const auto w = params.child("water");
    if (w.has("flow")) flow_.options = parseFlow(w.child("flow"));
    ship_.water = parseWater(w);
    if (flow_.options.on && cfg_.adr) w.fail("flow", "needs the explicit solver (solver: adr has no water inertia)");
    if (flow_.options.on && !cfg_.embedded.empty()) w.fail("flow", "PD-FEM (embedded points) is not supported yet");
  }
  if (params.has("contact")) ship_.contact = parseContact(params.child("contact"));
  if (params.has("short_range")) short_range_.options = parseShortRange(params.child("short_range"));
  if ((ship_.water.on || ship_.contact.configured || short_range_.options.on) && cfg_.dimension != 3)
    params.fail(ship_.water.on ? "water" : ship_.contact.configured ? "contact" : "short_range", "needs dimension 3");
  guard_.read(params);
  params.finish();
  checkSizes(params, cfg_);
}

void PdModule::setup() {
  if (threads_ > 0) omp_set_num_threads(threads_);
  model_.build(cfg_);
  setupSheetBending();
  ship_.setup(model_);
  short_range_.setup(model_);
  floes_.setup(model_, cfg_);
  flow_.setup(model_, ship_.water);
  if (ship_.water.on || ship_.contact.configured || short_range_.options.on) setExternalForces();
}

// The sheet's bending stiffness and flexural strength (summary keys), and s0 from
// `material.flexural_strength`: s0 = sigma_f h^2 s_hat / (6 D_pd), s_hat the largest bond stretch
// per unit curvature (docs/pd.md, "A thin sheet in bending").
void PdModule::setupSheetBending() {
  if (cfg_.dimension != 3) return;
  try {
    sheet_ = model_.sheetBending();
  } catch (const std::exception& e) {
    if (cfg_.flexural_strength > 0)
      throw std::runtime_error(std::string("pd: material.flexural_strength: ") + e.what());
    return;
  }
  have_sheet_ = true;
  if (cfg_.flexural_strength > 0) {
    const double h = sheet_.thickness;
    model_.setCriticalStretch(cfg_.flexural_strength * h * h * sheet_.stretch_per_curvature / (6.0 * sheet_.stiffness));
    sheet_ = model_.sheetBending();
    std::fprintf(stderr, "pd: critical stretch %.6g from the flexural strength %.6g Pa (sheet: %d layers, D_pd/D = %.4f)\n",
                 model_.config().critical_stretch, cfg_.flexural_strength, sheet_.layers,
                 sheet_.stiffness / sheet_.plate_stiffness);
  }
}

void PdModule::setExternalForces() {
  model_.external_forces = [this](std::array<std::vector<double>, 3>& f) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    short_range_.apply(model_, f);
    const auto t1 = Clock::now();
    ship_.apply(model_, f);
    const auto t2 = Clock::now();
    flow_.apply(model_, f);  // last: its pressure solve needs every other force
    time_short_range_s_ += std::chrono::duration<double>(t1 - t0).count();
    time_contact_s_ += std::chrono::duration<double>(t2 - t1).count();
    time_water_flow_s_ += std::chrono::duration<double>(Clock::now() - t2).count();
  };
}

double PdModule::stableTimeStep() const {
  double dt = model_.stableTimeStep();
  // Eq. 14 with the springs of max_contacts short-range contacts added to the stiffest
  // particle's bond sum: 1/dt^2 = (sum c V/xi + K_sr) / (2 rho).
  const double ksr = short_range_.stiffnessSum(model_);
  if (ksr > 0) dt = 1.0 / std::sqrt(1.0 / (dt * dt) + ksr / (2.0 * cfg_.density));
  return std::min({dt, ship_.stableTimeStep(model_), flow_.stableTimeStep()});
}

void PdModule::adoptMesh(const std::string& mesh, const floe::CouplingMesh& source) {
  if (mesh != "hull") throw std::runtime_error("pd: adopts only mesh 'hull', not '" + mesh + "'");
  ship_.adoptHull(source);
  if (!model_.external_forces) setExternalForces();
}

floe::CouplingMesh PdModule::couplingMesh(const std::string& mesh) {
  if (mesh == "hull") return ship_.hullMesh();
  if (mesh != "embedded") throw std::runtime_error("pd: no mesh '" + mesh + "'");
  floe::CouplingMesh m;
  for (std::uint32_t g : model_.embeddedSites()) {
    const auto x = model_.position(g);
    m.points.insert(m.points.end(), x.begin(), x.end());
  }
  return m;
}

void PdModule::initialize(double dt) {
  dt_ = dt;
  ship_.setDt(dt);
  flow_.setDt(dt);
  if (ship_.hullOn() && dt > ship_.stableTimeStep(model_)) {
    const std::string buf =
        fmt::format("pd: dt {:.6g} s is above the contact stable dt {:.6g} s (contact.csh_factor too large?)", dt,
                    ship_.stableTimeStep(model_));
    throw std::runtime_error(buf);
  }
  if (flow_.on() && dt > flow_.stableTimeStep()) {
    const std::string buf = fmt::format("pd: dt {:.6g} s is above the water.flow gravity-wave stable dt {:.6g} s", dt,
                                        flow_.stableTimeStep());
    throw std::runtime_error(buf);
  }
  stable_dt_ = stableTimeStep();
  model_.initialize(dt);
  // Energy-balance guard: initial energy, and an absolute floor (the elastic energy of the whole
  // body at a uniform strain of 1e-9, far below anything a run resolves) for a run at rest.
  guard_.start(model_.currentEnergy());
  {
    std::size_t real = model_.particleCount() - model_.embeddedSites().size();
    guard_floor_ = 0.5 * cfg_.youngs_modulus * 1e-18 * static_cast<double>(real) * model_.particleVolume();
  }
  // Residual: free components of the real (not embedded) particles; load norm ||b V||.
  const auto& sites = model_.particleSites();
  const double tol = 1e-6 * cfg_.dx, V = model_.particleVolume();
  resid_mask_.assign(sites.size(), 0);
  double ln = 0;
  for (std::size_t p = 0; p < sites.size(); ++p) {
    if (model_.embedded(sites[p])) continue;
    const auto x = model_.position(sites[p]);
    unsigned m = (1u << cfg_.dimension) - 1;
    for (const auto& b : cfg_.boundary)
      if (b.box.contains(x, tol)) m &= ~b.components;
    resid_mask_[p] = static_cast<std::uint8_t>(m);
    std::array<double, 3> bf{0, 0, 0};
    for (const auto& b : cfg_.body_force)
      if (b.box.contains(x, tol))
        for (int d = 0; d < 3; ++d) bf[d] += b.value[d];
    for (int d = 0; d < 3; ++d) ln += bf[d] * V * bf[d] * V;
  }
  load_norm_ = std::sqrt(ln);
  probe_sites_.clear();
  probe_inner_.clear();
  if (probe_.on) {
    Box inner = probe_.box;
    inner.lo[0] -= cfg_.dx;
    inner.hi[0] -= cfg_.dx;
    for (std::size_t p = 0; p < sites.size(); ++p) {
      if (model_.embedded(sites[p])) continue;
      const auto x = model_.position(sites[p]);
      if (probe_.box.contains(x, tol)) probe_sites_.push_back(sites[p]);
      if (inner.contains(x, tol)) probe_inner_.push_back(sites[p]);
    }
    if (probe_sites_.empty()) throw std::runtime_error("pd: probe box holds no particle");
    if (probe_.extrapolate && probe_inner_.size() != probe_sites_.size())
      throw std::runtime_error("pd: probe.extrapolate_x needs the probe box shifted one dx in -x to hold as many particles");
  }
}

double PdModule::probeValue() const {
  const auto& u = model_.displacement()[probe_.component];
  double a = 0, xa = 0, b = 0;
  for (std::uint32_t g : probe_sites_) { a += u[g]; xa += model_.position(g)[0]; }
  a /= probe_sites_.size();
  xa /= probe_sites_.size();
  if (!probe_.extrapolate) return a;
  for (std::uint32_t g : probe_inner_) b += u[g];
  b /= probe_inner_.size();
  return a + (probe_.face_x - xa) / cfg_.dx * (a - b);
}

void PdModule::readData(const std::string& mesh, const std::string& field, std::span<const double> values) {
  if (mesh == "hull" && field == "position") return ship_.setHullPositions(values);
  if (mesh != "embedded" || field != "displacement")
    throw std::runtime_error("pd: reads only embedded.displacement, not " + mesh + "." + field);
  if (values.size() != 3 * model_.embeddedSites().size())
    throw std::runtime_error("pd: embedded.displacement has " + std::to_string(values.size()) + " values, expected " +
                             std::to_string(3 * model_.embeddedSites().size()));
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i])) {
      const auto x = model_.position(model_.embeddedSites()[i / 3]);
      const std::string buf = fmt::format(
          "pd: input embedded.displacement is not finite ({:g}) at embedded point {} ({:.6g}, {:.6g}, {:.6g}) m, step "
          "{}",
          values[i], i / 3, x[0], x[1], x[2], static_cast<unsigned long long>(steps_));
      throw std::runtime_error(buf);
    }
  model_.setEmbeddedDisplacement(values.data());
}

void PdModule::advance(const floe::StepInfo& step) {
  double global[2];
  const double* g = nullptr;
  if (cfg_.adr && step.global && step.global->count("adr_num") && step.global->count("adr_den")) {
    global[0] = step.global->at("adr_num");
    global[1] = step.global->at("adr_den");
    g = global;
  }
  // The strain energy only where it is read: the recorded steps' scalars and the guard on those
  // steps (checkGuards). Elsewhere the grouped bond loop runs, with the same forces bitwise.
  model_.step(step.step, step.dt, g, step.scalars_recorded);
  if (ship_.contact.crushing_at_contact) {  // contact.hpp: crushing as the only failure at the contact
    model_.crushParticles(ship_.overrunSites());
    model_.setUnbreakable(ship_.crushingSites());
  }
  steps_ = step.step + 1;
  const auto t0 = std::chrono::steady_clock::now();
  if (step.scalars_recorded) max_speed_ = std::max(0.0, fastestParticle().second);
  checkGuards(step);
  time_guard_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Stability guards, every step. Cheap: the kinetic energy is a reduction over every particle's
// velocity computed anyway, so a NaN or Inf anywhere in the state shows in it (and in the strain
// energy when computed); only then are the particles scanned for the first bad one.
// Energy balance: bond breaking and ADR damping only dissipate, so a stable run never holds
// more than E0 + W (initial energy + work of the non-bond forces, StepSums::work); the run stops
// when E = K + U exceeds guard.energy_growth x (E0 + max(W, 0)) + kWorkFloor x W_abs + floor.
// U is the strain energy where it is computed: `energy: true` on the steps whose scalars are
// recorded (output.interval; every step with --record or time.stop_when). Elsewhere, and with
// `energy: false`, the bound is checked on K alone (K <= E: the same bound holds, and an
// instability grows K as fast).
void PdModule::checkGuards(const floe::StepInfo& step) {
  const auto& s = model_.sums();
  const bool with_strain = cfg_.energy && s.strain_computed;
  const double e = s.kinetic + (with_strain ? s.strain : 0.0);
  std::string buf;
  if (!std::isfinite(e)) {
    const auto& sites = model_.particleSites();
    const auto& u = model_.displacement();
    const auto& v = model_.velocity();
    for (std::size_t p = 0; p < sites.size(); ++p) {
      const std::uint32_t g = sites[p];
      bool bad = false;
      for (int d = 0; d < 3; ++d) bad = bad || !std::isfinite(u[d][g]) || !std::isfinite(v[d][g]);
      if (!bad) continue;
      const auto x = model_.position(g);
      buf = fmt::format(
          "pd: non-finite state at step {} (t = {:.6g} s): particle {} at ({:.6g}, {:.6g}, {:.6g}) m has "
          "u = ({:.3g}, {:.3g}, {:.3g}), v = ({:.3g}, {:.3g}, {:.3g}); dt {:.6g} s vs stable dt {:.6g} s: dt above the "
          "stable limit?",
          static_cast<unsigned long long>(step.step), step.time, p, x[0], x[1], x[2], u[0][g], u[1][g], u[2][g],
          v[0][g], v[1][g], v[2][g], step.dt, stable_dt_);
      throw std::runtime_error(buf);
    }
  }

  if (!std::isfinite(e)) {
    // The state is finite but its energy overflows: name the fastest particle.
    const auto [worst, vmax] = fastestParticle();
    const auto& sites = model_.particleSites();
    const auto x = sites.empty() ? std::array<double, 3>{0, 0, 0} : model_.position(sites[worst]);
    buf = fmt::format(
        "pd: non-finite energy at step {} (kinetic {:g} J, strain {:g} J); fastest particle {} at ({:.6g}, "
        "{:.6g}, {:.6g}) m, |v| = {:g}; dt above the stable limit, or loads too large?",
        static_cast<unsigned long long>(step.step), s.kinetic, s.strain, worst, x[0], x[1], x[2], vmax);
    throw std::runtime_error(buf);
  }
  guard_.addWork(s.work);
  if (!guard_.due(step.step)) return;
  const double E = s.kinetic_mass + (with_strain ? s.strain : 0.0);
  // Leapfrog: K and U at t_n, the work up to t_n. ADR reports K at t_{n+1/2}: the work up to
  // t_{n+1/2} (+ the f^n half of the coming interval).
  const double work = guard_.work() + (cfg_.adr ? model_.pendingWork() : 0.0);
  const double floor = kWorkFloor * guard_.workAbs() + s.impulse + guard_floor_;
  const double bound = guard_.bound(work, floor);
  if (!(E > bound)) return;
  const auto [worst, vmax] = fastestParticle();
  const auto& sites = model_.particleSites();
  const auto x = sites.empty() ? std::array<double, 3>{0, 0, 0} : model_.position(sites[worst]);
  std::string hint = "dt above the stable limit?";
  if (ship_.contactPairs() > 0)
    hint += " Hull contact is active (" + std::to_string(ship_.contactPairs()) +
            " pairs): contact stiffness (contact.csh_factor) too high for dt?";
  if (!model_.embeddedSites().empty()) hint += " Or the coupled module's embedded.displacement unstable?";
  buf = fmt::format(
      "pd: energy balance violated at step {} (t = {:.6g} s): {} {:.4g} J exceeds guard.energy_growth = {:g} x "
      "(initial energy {:.4g} J + work of loads, contact, water, boundaries and coupling {:.4g} J) + {:.3g} J: "
      "the run creates energy; fastest particle {} at ({:.6g}, {:.6g}, {:.6g}) m, |v| = {:.4g} m/s; dt {:.6g} s vs "
      "stable dt {:.6g} s: {}",
      static_cast<unsigned long long>(step.step), step.time,
      with_strain
          ? "kinetic + elastic energy"
          : (cfg_.energy ? "kinetic energy (strain energy not computed this step)" : "kinetic energy (energy: false)"),
      E, guard_.energyGrowth(), guard_.e0(), std::max(work, 0.0), floor, worst, x[0], x[1], x[2], vmax, step.dt,
      stable_dt_, hint.c_str());
  throw std::runtime_error(buf);
}

void PdModule::writeData(const std::string& mesh, const std::string& field, std::span<double> values) {
  if (mesh == "hull" && field == "force") return ship_.hullForce(values);
  if (mesh != "embedded" || field != "force")
    throw std::runtime_error("pd: writes only embedded.force, not " + mesh + "." + field);
  if (values.size() != 3 * model_.embeddedSites().size()) throw std::runtime_error("pd: embedded.force size mismatch");
  model_.embeddedForce(values.data());
}

// The fastest real particle: its index in particleSites() (the first of equal speeds) and its |v|
// (-1 without particles).
std::pair<std::size_t, double> PdModule::fastestParticle() const {
  const auto& sites = model_.particleSites();
  const auto& v = model_.velocity();
  std::size_t worst = 0;
  double vmax = -1;
  for (std::size_t p = 0; p < sites.size(); ++p) {
    const std::uint32_t g = sites[p];
    const double w = std::sqrt(v[0][g] * v[0][g] + v[1][g] * v[1][g] + v[2][g] * v[2][g]);
    if (w > vmax) {
      vmax = w;
      worst = p;
    }
  }
  return {worst, vmax};
}

void PdModule::scalars(floe::Scalars& out) const {
  const auto& s = model_.sums();
  out.set("kinetic_energy", s.kinetic);
  out.set("max_speed_m_per_s", max_speed_);
  if (cfg_.energy) {
    out.set("strain_energy", s.strain);
    out.set("total_energy", s.kinetic + s.strain);
  }
  out.set("bonds_broken_in_step", static_cast<double>(s.broken / 2));
  out.set("boundary_force_x", s.boundary_force[0]);
  out.set("boundary_force_y", s.boundary_force[1]);
  if (cfg_.dimension == 3) out.set("boundary_force_z", s.boundary_force[2]);
  if (cfg_.adr) {
    out.set("sum:adr_num", s.adr_num);
    out.set("sum:adr_den", s.adr_den);
    out.set("adr_damping", model_.adrDamping());
    // ||f V|| over free components of real particles (f includes the body force) relative to
    // max(||b V||, ||coupling forces||): the PD analogue of the FEM relative_residual.
    const auto& sites = model_.particleSites();
    const auto& f = model_.forceDensity();
    const double V = model_.particleVolume();
    double r = 0;
    for (std::size_t p = 0; p < sites.size() && p < resid_mask_.size(); ++p)
      for (int d = 0; d < 3; ++d)
        if (resid_mask_[p] & (1u << d)) r += f[d][sites[p]] * V * f[d][sites[p]] * V;
    double e = 0;
    for (std::uint32_t g : model_.embeddedSites())
      for (int d = 0; d < 3; ++d) e += f[d][g] * V * f[d][g] * V;
    const double den = std::max(load_norm_, std::sqrt(e));
    out.set("relative_residual", den > 0 ? std::sqrt(r) / den : std::sqrt(r));
  }
  if (probe_.on) out.set("tip_deflection", probeValue());
  ship_.scalars(out);
  short_range_.scalars(out);
  flow_.scalars(out);
}

void PdModule::writeOutput(const floe::OutputRequest& request) {
  const auto& sites = model_.particleSites();
  if (!writer_.isOpen() && writer_.open(request.dir, request.name) == floe::FieldSeriesWriter::Opened::Fresh) {
    out_points_.resize(3 * sites.size());
    for (std::size_t p = 0; p < sites.size(); ++p) {
      const auto x = model_.position(sites[p]);
      for (int d = 0; d < 3; ++d) out_points_[3 * p + d] = x[d];
    }
    writer_.setMesh(out_points_, floe::Topology::Polyvertex);
  }
  writer_.beginStep(request.time);
  out_buf_.resize(3 * sites.size());
  for (std::size_t p = 0; p < sites.size(); ++p)
    for (int d = 0; d < 3; ++d) out_buf_[3 * p + d] = model_.displacement()[d][sites[p]];
  writer_.pointField("displacement", out_buf_, 3);
  const auto dmg = model_.damageField();
  writer_.pointField("damage", dmg, 1);
  floes_.update(model_, ship_);
  writer_.pointField("floe", std::vector<double>(floes_.labels().begin(), floes_.labels().end()), 1);
  writer_.endStep();
  if (request.last) writer_.close();
}

std::map<std::string, double> PdModule::summary() const {
  const auto dmg = model_.damageField();
  const auto& sites = model_.particleSites();
  const double band = tips_.band > 0 ? tips_.band : model_.horizon();
  double left = kInf, right = -kInf, maxd = 0;
  for (std::size_t p = 0; p < sites.size(); ++p) {
    maxd = std::max(maxd, dmg[p]);
    const auto x = model_.position(sites[p]);
    if (dmg[p] >= tips_.threshold && std::abs(x[1] - tips_.line_y) <= band) {
      left = std::min(left, x[0]);
      right = std::max(right, x[0]);
    }
  }
  if (!(right >= left)) left = right = 0;  // no damaged particle near the line
  std::map<std::string, double> r;
  if (probe_.on) r["tip_deflection_m"] = probeValue();
  r.insert({{"crack_tip_left_m", left},
          {"crack_tip_right_m", right},
          {"crack_length_m", right - left},
          {"broken_bonds", static_cast<double>(model_.brokenBonds())},
          {"max_damage", maxd},
          {"particles", static_cast<double>(model_.particleCount())}});
  if (have_sheet_) {  // the lattice sheet in bending (docs/pd.md)
    r["sheet_bending_stiffness_ratio"] = sheet_.stiffness / sheet_.plate_stiffness;
    if (std::isfinite(sheet_.flexural_strength)) r["sheet_flexural_strength_Pa"] = sheet_.flexural_strength;
  }
  if (std::isfinite(model_.config().critical_stretch)) r["critical_stretch"] = model_.config().critical_stretch;
  // Where the time went (this process, wall seconds; docs/performance.md).
  const auto& pt = model_.phaseTimes();
  r.insert({{"force_wall_s", pt.force_s},
            {"update_wall_s", pt.update_s},
            {"short_range_wall_s", time_short_range_s_},
            {"contact_wall_s", time_contact_s_},
            {"water_flow_wall_s", time_water_flow_s_},
            {"guard_wall_s", time_guard_s_}});
  return r;
}

// Checkpoint: the model's state (u, v, f, bonds, ADR), the ship-ice state (hull, reactions,
// diagnostics), the guard's energy balance, the step counter and the field writer.
void PdModule::saveCheckpoint(const std::string& path) const {
  floe::CheckpointWriter w(path, "floe-pd");
  model_.saveState(w);
  ship_.saveState(w);
  short_range_.saveState(w);
  floes_.saveState(w);
  flow_.saveState(w);
  w.scalar("module_dt_s", dt_);
  w.integer("module_steps", static_cast<std::int64_t>(steps_));
  w.scalar("guard_e0_J", guard_.e0());
  w.scalar("guard_work_J", guard_.work());
  w.scalar("guard_work_abs_J", guard_.workAbs());
  w.scalar("guard_floor_J", guard_floor_);
  w.putText("fields", writer_.snapshot());
  w.commit();
}

void PdModule::restoreCheckpoint(const std::string& path) {
  floe::CheckpointReader r(path, "floe-pd");
  model_.restoreState(r, path);
  ship_.restoreState(r);
  if (ship_.contact.crushing_at_contact) model_.setUnbreakable(ship_.crushingSites());
  short_range_.restoreState(r);
  floes_.restoreState(r);
  flow_.restoreState(r);
  // The layout of the positional array written before issue 14.
  const floe::CheckpointLegacy state(r, "module_state", {"module_dt_s", "module_steps", "guard_e0_J", "guard_work_J",
                                                          "guard_work_abs_J", "guard_floor_J"});
  if (state.scalar("module_dt_s") != dt_) throw std::runtime_error("pd: checkpoint " + path + " was written with another dt");
  steps_ = static_cast<std::uint64_t>(state.integer("module_steps"));
  guard_.restore(state.scalar("guard_e0_J"), state.scalar("guard_work_J"), state.scalar("guard_work_abs_J"));
  guard_floor_ = state.scalar("guard_floor_J");
  writer_.restore(r.text("fields"));  // resumed at the next writeOutput
}

std::map<std::string, double> PdModule::finalize() {
  if (writer_.isOpen()) writer_.close();
  auto r = summary();
  ship_.results(r);
  short_range_.results(r);
  floes_.update(model_, ship_);
  floes_.results(model_, ship_.hullOn(), r);
  flow_.results(r);
  return r;
}

}  // namespace floe::pd
