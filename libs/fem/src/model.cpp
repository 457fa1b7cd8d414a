// Eigen 3.4 AVX-512 kernels trip a false -Wmaybe-uninitialized in GCC 12 (Eigen issue 2541).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "floe/fem/model.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>

namespace floe::fem {

namespace {

std::array<double, 3> vec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

Box parseBox(const Params& b) {
  Box box;
  auto o = b.numbers("origin", std::vector<double>{0, 0, 0}, 3);
  auto s = b.numbers("size", 3, Range::nonNegative());
  auto d = b.numbers("divisions", 3, Range::closed(0, 1e6));
  for (int a = 0; a < 3; ++a) {
    box.origin[a] = o[a];
    box.size[a] = s[a];
    box.divisions[a] = static_cast<int>(d[a]);
    if (d[a] != std::floor(d[a])) b.fail("divisions", "must be whole numbers");
  }
  return box;
}

}  // namespace

void Model::configure(const Params& p) {
  static_analysis = p.choice("analysis", "dynamic", {"static", "dynamic"}) == "static";
  element_name = p.choice("element", element_names.front(), element_names);
  type = element_name == "quad4" ? ElementType::Quad4 : ElementType::Hex8;
  dim = type == ElementType::Hex8 ? 3 : 2;
  formulation = p.choice("formulation", "incompatible", {"incompatible", "full"}) == "full"
                    ? Formulation::Full : Formulation::Incompatible;
  thickness = p.number("thickness", 1.0, Range::positive());
  if (type == ElementType::Hex8 && p.has("thickness")) p.fail("thickness", "only for element: quad4");
  {
    Params m = p.child("material");
    material.E = m.number("E", Range::positive());
    material.nu = m.number("nu", Range{-1.0, 0.5, true, true});
    material.rho = m.number("rho", Range::positive());
  }
  {
    Params m = p.child("mesh");
    boxes.clear();
    if (m.has("boxes")) {
      for (const Params& b : m.list("boxes", true)) boxes.push_back(parseBox(b));
    } else {
      boxes.push_back(parseBox(m));
    }
    for (std::size_t i = 0; i < boxes.size(); ++i)
      for (int a = 0; a < dim; ++a)
        if (boxes[i].divisions[a] < 1 || !(boxes[i].size[a] > 0))
          m.fail(m.has("boxes") ? "boxes." + std::to_string(i) : "divisions",
                 "needs size > 0 and divisions >= 1 along " + std::string(1, char('x' + a)));
    // Refuse a mesh that cannot fit in memory before build() allocates it. Lower bound of what
    // the modules hold: per element its dof map, connectivity and type; per dof ~16 vectors
    // (mass, constraints, u, v, forces, ...); the implicit solver's factor comes on top.
    double elements = 0, nodes = 0;
    for (const Box& b : boxes) {
      double e = 1, n = 1;
      for (int a = 0; a < dim; ++a) { e *= b.divisions[a]; n *= b.divisions[a] + 1.0; }
      elements += e;
      nodes += n;
    }
    const int npe = type == ElementType::Hex8 ? 8 : 4;
    const double bytes = elements * (npe * dim * 8.0 + npe * 8.0 + 4.0) + nodes * (3 * 8.0 + dim * 16 * 8.0);
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    const double mem = pages > 0 && page > 0 ? double(pages) * double(page) : 0.0;
    if (mem > 0 && bytes > 0.8 * mem) {
      const std::string buf = fmt::format(
          "the mesh has {:.3g} elements and {:.3g} nodes and needs at least {:.3g} GB of memory; "
          "this machine has {:.3g} GB: use fewer divisions",
          elements, nodes, bytes / 1e9, mem / 1e9);
      m.fail(m.has("boxes") ? "boxes" : "divisions", buf);
    }
  }
  // A box selection that misses every mesh box selects nothing: refuse it here, with its line.
  auto checkBox = [&](const Params& f, const Selection& sel) {
    if (!sel.has_box) return;
    for (const Box& b : boxes) {
      bool overlap = true;
      for (int a = 0; a < dim; ++a) {
        const double tol = 1e-9 * std::max(b.size[a], 1e-300);
        overlap = overlap && sel.box_max[a] >= b.origin[a] - tol && sel.box_min[a] <= b.origin[a] + b.size[a] + tol;
      }
      if (overlap) return;
    }
    f.fail("box", "does not overlap the mesh");
  };
  fixes_.clear();
  for (const Params& f : p.list("fixed")) {
    Fix fx;
    fx.sel = parseSelection(f);
    checkBox(f, fx.sel);
    fx.comp = readComponents(f, "components", 3);  // checked against the mesh dimension later
    fixes_.push_back(fx);
  }
  for (const Params& f : p.list("velocity")) {
    Fix fx;
    fx.sel = parseSelection(f);
    checkBox(f, fx.sel);
    fx.comp = readComponents(f, "components", 3);  // checked against the mesh dimension later
    fx.vel = vec3(f.numbers("value", 3));
    fixes_.push_back(fx);
  }
  forces_.clear();
  for (const Params& f : p.list("forces")) {
    Force fo;
    fo.sel = parseSelection(f);
    checkBox(f, fo.sel);
    if (f.has("value") == f.has("total")) f.fail("value", "give exactly one of value and total");
    fo.total = f.has("total");
    fo.value = vec3(f.numbers(fo.total ? "total" : "value", 3));
    fo.until = f.has("until") ? f.number("until") : std::numeric_limits<double>::infinity();
    forces_.push_back(fo);
  }
  for (const Params& f : p.list("tractions")) {
    Force fo;
    fo.sel = parseSelection(f);
    checkBox(f, fo.sel);
    fo.traction = true;
    if (fo.sel.face_axis < 0) f.fail("face", "a traction needs a face");
    if (f.has("value") == f.has("total")) f.fail("value", "give exactly one of value and total");
    fo.total = f.has("total");
    fo.value = vec3(f.numbers(fo.total ? "total" : "value", 3));
    fo.until = f.has("until") ? f.number("until") : std::numeric_limits<double>::infinity();
    forces_.push_back(fo);
  }
  gravity = vec3(p.numbers("gravity", std::vector<double>{0, 0, 0}, 3));
  winklers_.clear();
  for (const Params& f : p.list("winkler")) {
    Winkler w;
    w.sel = parseSelection(f);
    checkBox(f, w.sel);
    if (w.sel.face_axis < 0) f.fail("face", "a Winkler foundation needs a face");
    w.k = f.number("stiffness", Range::nonNegative());
    const std::string c = f.choice("component", std::string(1, char('x' + w.sel.face_axis)), {"x", "y", "z"});
    w.comp = c[0] - 'x';
    winklers_.push_back(w);
  }
  interface_sel_ = Selection{};
  if (p.has("interface")) interface_sel_ = parseSelection(p.child("interface"));
  has_probe = p.has("probe");
  if (has_probe) {
    Params pr = p.child("probe");
    probe_sel_ = parseSelection(pr);
    probe_component = pr.choice("component", dim == 3 ? "z" : "y", {"x", "y", "z"})[0] - 'x';
  }
  {
    std::string d = "auto";
    damping_alpha = 0;
    if (p.has("damping")) {
      Params d_p = p.child("damping");
      d = d_p.choice("type", "auto", {"auto", "none", "mass", "adr"});
      damping_alpha = d_p.number("alpha", 0.0, Range::nonNegative());
    }
    if (d == "auto") d = static_analysis ? "adr" : (damping_alpha > 0 ? "mass" : "none");
    damping = d;
  }
  solver = p.choice("solver", solver_names.front(), solver_names);
  initial_static = p.choice("initial_state", "rest", {"rest", "static"}) == "static";
  // Dimension checks of the component flags.
  if (dim == 2) {
    for (const Winkler& w : winklers_)
      if (w.comp == 2) p.fail("winkler", "component z in a 2D (quad4) mesh");
    if (has_probe && probe_component == 2) p.fail("probe", "component z in a 2D (quad4) mesh");
  }
}

void Model::build() {
  buildMesh();
  const std::size_t nn = mesh.nodeCount(), ne = mesh.elementCount();
  const int npe = mesh.nodes_per_element;
  nd = npe * dim;
  ndof = nn * dim;
  mass.assign(ndof, 0.0);
  spring.assign(ndof, 0.0);
  constrained.assign(ndof, 0);
  prescribed_velocity.assign(ndof, 0.0);
  loads.clear();

  // Element matrices, one per distinct element shape (a structured box has one).
  std::map<std::vector<long long>, std::int32_t> shapes;
  etype_.assign(ne, 0);
  edof_.assign(ne * nd, 0);
  ktypes_.clear();
  std::vector<double> mtypes;  // npe lumped masses per type
  const double tol = mesh.tolerance();
  for (std::size_t e = 0; e < ne; ++e) {
    const std::int64_t* en = &mesh.conn[e * npe];
    std::vector<long long> key(npe * dim);
    for (int i = 0; i < npe; ++i)
      for (int c = 0; c < dim; ++c) key[i * dim + c] = std::llround((mesh.x[3 * en[i] + c] - mesh.x[3 * en[0] + c]) / tol);
    auto it = shapes.find(key);
    std::int32_t t;
    if (it == shapes.end()) {
      t = static_cast<std::int32_t>(shapes.size());
      shapes.emplace(key, t);
      ktypes_.resize(ktypes_.size() + std::size_t(nd) * nd);
      mtypes.resize(mtypes.size() + npe);
      double* K = &ktypes_[std::size_t(t) * nd * nd];
      if (type == ElementType::Hex8) {
        double xe[8][3], me[8];
        for (int i = 0; i < 8; ++i)
          for (int c = 0; c < 3; ++c) xe[i][c] = mesh.x[3 * en[i] + c];
        hex8Stiffness(xe, material, formulation, K);
        hex8LumpedMass(xe, material.rho, me);
        std::copy(me, me + 8, &mtypes[std::size_t(t) * 8]);
      } else {
        double xe[4][2], me[4];
        for (int i = 0; i < 4; ++i)
          for (int c = 0; c < 2; ++c) xe[i][c] = mesh.x[3 * en[i] + c];
        quad4Stiffness(xe, material, thickness, formulation, K);
        quad4LumpedMass(xe, material.rho, thickness, me);
        std::copy(me, me + 4, &mtypes[std::size_t(t) * 4]);
      }
    } else {
      t = it->second;
    }
    etype_[e] = t;
    for (int i = 0; i < npe; ++i) {
      for (int c = 0; c < dim; ++c) {
        edof_[e * nd + i * dim + c] = static_cast<std::int32_t>(en[i] * dim + c);
        mass[en[i] * dim + c] += mtypes[std::size_t(t) * npe + i];
      }
    }
  }
  etype_count_ = shapes.size();

  // Highest frequency bound: max over element types of lambda_max(M_e^-1/2 K_e M_e^-1/2).
  double w2 = 0;
  for (std::size_t t = 0; t < etype_count_; ++t) {
    Eigen::MatrixXd A(nd, nd);
    for (int i = 0; i < nd; ++i)
      for (int j = 0; j < nd; ++j)
        A(i, j) = ktypes_[t * nd * nd + i * nd + j] /
                  std::sqrt(mtypes[t * npe + i / dim] * mtypes[t * npe + j / dim]);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A, Eigen::EigenvaluesOnly);
    w2 = std::max(w2, es.eigenvalues().maxCoeff());
  }

  // Constraints (fixed components and prescribed velocities).
  for (const Fix& f : fixes_)
    for (std::int64_t n : selectNodes(mesh, f.sel))
      for (int c = 0; c < dim; ++c)
        if (f.comp[c]) {
          constrained[n * dim + c] = 1;
          prescribed_velocity[n * dim + c] = f.vel[c];
        }
  // Winkler foundation: k * lumped area on the chosen component.
  double wk = 0;
  for (const Winkler& w : winklers_) {
    if (w.comp >= dim) throw std::runtime_error("winkler: component outside the mesh dimension");
    auto area = faceNodeAreas(mesh, w.sel, thickness);
    for (std::size_t n = 0; n < nn; ++n) spring[n * dim + w.comp] += w.k * area[n];
  }
  for (std::size_t i = 0; i < ndof; ++i) wk = std::max(wk, spring[i] / mass[i]);
  omega_max = std::sqrt(w2 + wk);

  // Loads.
  for (const Force& f : forces_) {
    Load l;
    l.f.assign(ndof, 0.0);
    l.until = f.until;
    if (f.traction) {
      auto area = faceNodeAreas(mesh, f.sel, thickness);
      double total_area = 0;
      for (double a : area) total_area += a;
      if (!(total_area > 0)) throw std::runtime_error("traction: the selected face is empty");
      for (std::size_t n = 0; n < nn; ++n)
        for (int c = 0; c < dim; ++c)
          l.f[n * dim + c] = area[n] * (f.total ? f.value[c] / total_area : f.value[c]);
    } else {
      auto nodes = selectNodes(mesh, f.sel);
      if (nodes.empty()) throw std::runtime_error("forces: the selected node set is empty");
      for (std::int64_t n : nodes)
        for (int c = 0; c < dim; ++c)
          l.f[n * dim + c] += f.total ? f.value[c] / double(nodes.size()) : f.value[c];
    }
    loads.push_back(std::move(l));
  }
  if (gravity[0] != 0 || gravity[1] != 0 || gravity[2] != 0) {
    Load l;
    l.f.assign(ndof, 0.0);
    for (std::size_t i = 0; i < ndof; ++i) l.f[i] = mass[i] * gravity[i % dim];
    loads.push_back(std::move(l));
  }
}

// The mesh and the node and element sets that need no element matrix: the coupling interface
// and the probe (floe-fem-dealii uses these alone).
void Model::buildMesh() {
  mesh = buildBoxMesh(type, boxes);
  dim = mesh.dim;
  const std::size_t nn = mesh.nodeCount();
  const int npe = mesh.nodes_per_element;
  // Coupling interface: the element set and its nodes, cells renumbered.
  interface_nodes.clear();
  interface_cells.clear();
  {
    auto elems = selectElements(mesh, interface_sel_);
    std::vector<std::int64_t> local(nn, -1);
    for (std::int64_t e : elems)
      for (int i = 0; i < npe; ++i) {
        const std::int64_t n = mesh.conn[e * npe + i];
        if (local[n] < 0) {
          local[n] = 0;
        }
      }
    for (std::size_t n = 0; n < nn; ++n)
      if (local[n] >= 0) {
        local[n] = static_cast<std::int64_t>(interface_nodes.size());
        interface_nodes.push_back(static_cast<std::int64_t>(n));
      }
    for (std::int64_t e : elems)
      for (int i = 0; i < npe; ++i) interface_cells.push_back(local[mesh.conn[e * npe + i]]);
  }

  // Probe: the node set, its (area) weights and its centre node(s).
  probe_nodes.clear();
  probe_weights.clear();
  probe_centre.clear();
  if (has_probe) {
    if (probe_component >= dim) throw std::runtime_error("probe: component outside the mesh dimension");
    probe_nodes = selectNodes(mesh, probe_sel_);
    if (probe_nodes.empty()) throw std::runtime_error("probe: the selected node set is empty");
    std::vector<double> area;
    if (probe_sel_.face_axis >= 0) area = faceNodeAreas(mesh, probe_sel_, thickness);
    double wsum = 0, c[3] = {0, 0, 0};
    for (std::int64_t n : probe_nodes) {
      const double w = area.empty() ? 1.0 : area[n];
      probe_weights.push_back(w);
      wsum += w;
      for (int a = 0; a < 3; ++a) c[a] += w * mesh.x[3 * n + a];
    }
    if (!(wsum > 0)) throw std::runtime_error("probe: zero area");
    for (double& w : probe_weights) w /= wsum;
    for (double& v : c) v /= wsum;
    double dmin = std::numeric_limits<double>::infinity();
    std::vector<double> dist;
    for (std::int64_t n : probe_nodes) {
      double d2 = 0;
      for (int a = 0; a < 3; ++a) d2 += std::pow(mesh.x[3 * n + a] - c[a], 2);
      dist.push_back(std::sqrt(d2));
      dmin = std::min(dmin, dist.back());
    }
    // Equidistant nearest nodes: their mean is the bilinear value at the centre.
    for (std::size_t i = 0; i < probe_nodes.size(); ++i)
      if (dist[i] <= dmin + 1e-6 * mesh.min_edge) probe_centre.push_back(probe_nodes[i]);
  }
}

void Model::internalForce(const double* u, double* f) const {
  std::fill(f, f + ndof, 0.0);
  const std::size_t ne = etype_.size();
  const int n = nd;
  double ue[24];
  for (std::size_t e = 0; e < ne; ++e) {
    const double* K = &ktypes_[std::size_t(etype_[e]) * n * n];
    const std::int32_t* d = &edof_[e * n];
    for (int i = 0; i < n; ++i) ue[i] = u[d[i]];
    for (int i = 0; i < n; ++i) {
      const double* Ki = K + i * n;
      double s = 0;
      for (int j = 0; j < n; ++j) s += Ki[j] * ue[j];
      f[d[i]] += s;
    }
  }
  for (std::size_t i = 0; i < ndof; ++i) f[i] += spring[i] * u[i];
}

void Model::externalForce(double t, double* f) const {
  std::fill(f, f + ndof, 0.0);
  for (const Load& l : loads)
    if (l.activeAt(t))
      for (std::size_t i = 0; i < ndof; ++i) f[i] += l.f[i];
}

Eigen::SparseMatrix<double> Model::stiffness() const {
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(etype_.size() * nd * nd + ndof);
  for (std::size_t e = 0; e < etype_.size(); ++e) {
    const double* K = &ktypes_[std::size_t(etype_[e]) * nd * nd];
    const std::int32_t* d = &edof_[e * nd];
    for (int i = 0; i < nd; ++i)
      for (int j = 0; j < nd; ++j) trip.emplace_back(d[i], d[j], K[i * nd + j]);
  }
  for (std::size_t i = 0; i < ndof; ++i)
    if (spring[i] != 0) trip.emplace_back(i, i, spring[i]);
  Eigen::SparseMatrix<double> K(ndof, ndof);
  K.setFromTriplets(trip.begin(), trip.end());
  return K;
}

void Model::prescribedDisplacement(double t, double* u) const {
  for (std::size_t i = 0; i < ndof; ++i) u[i] = constrained[i] ? prescribed_velocity[i] * t : 0.0;
}

double Model::probeCentre(const double* u) const {
  if (probe_centre.empty()) return 0;
  double s = 0;
  for (std::int64_t n : probe_centre) s += u[n * dim + probe_component];
  return s / double(probe_centre.size());
}

double Model::probeMean(const double* u) const {
  double s = 0;
  for (std::size_t i = 0; i < probe_nodes.size(); ++i) s += probe_weights[i] * u[probe_nodes[i] * dim + probe_component];
  return s;
}

double Model::supportForce(const double* fint, const double* fext) const {
  double s = 0;
  for (std::size_t i = 0; i < ndof; ++i)
    if (constrained[i] && int(i % dim) == probe_component) s += fext[i] - fint[i];
  return s;
}

void ReducedSolver::factor(const Model& model, double kc, double mc, const std::string& solver) {
  free_.clear();
  pres_.clear();
  std::vector<std::int64_t> map(model.ndof);
  for (std::size_t i = 0; i < model.ndof; ++i) {
    if (model.constrained[i]) {
      map[i] = -1 - static_cast<std::int64_t>(pres_.size());
      pres_.push_back(static_cast<std::int64_t>(i));
    } else {
      map[i] = static_cast<std::int64_t>(free_.size());
      free_.push_back(static_cast<std::int64_t>(i));
    }
  }
  Eigen::SparseMatrix<double> K = model.stiffness();
  std::vector<Eigen::Triplet<double>> tff, tfp;
  for (int k = 0; k < K.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, k); it; ++it) {
      const std::int64_t r = map[it.row()], c = map[it.col()];
      if (r < 0) continue;
      if (c >= 0) tff.emplace_back(r, c, kc * it.value());
      else tfp.emplace_back(r, -1 - c, kc * it.value());
    }
  for (std::size_t i = 0; i < free_.size(); ++i) tff.emplace_back(i, i, mc * model.mass[free_[i]]);
  Eigen::SparseMatrix<double> Aff(free_.size(), free_.size());
  Aff.setFromTriplets(tff.begin(), tff.end());
  Afp_.resize(free_.size(), pres_.size());
  Afp_.setFromTriplets(tfp.begin(), tfp.end());
  use_lu_ = solver == "lu";
  if (use_lu_) {
    lu_.analyzePattern(Aff);
    lu_.factorize(Aff);
    if (lu_.info() != Eigen::Success) throw std::runtime_error("SparseLU failed: " + lu_.lastErrorMessage());
  } else {
    ldlt_.compute(Aff);
    if (ldlt_.info() != Eigen::Success)
      throw std::runtime_error("SimplicialLDLT failed: is the structure constrained against rigid motion?");
  }
}

void ReducedSolver::solve(const double* rhs, double* x) const {
  Eigen::VectorXd b(free_.size()), xp(pres_.size());
  for (std::size_t i = 0; i < free_.size(); ++i) b(i) = rhs[free_[i]];
  for (std::size_t i = 0; i < pres_.size(); ++i) xp(i) = x[pres_[i]];
  if (pres_.size()) b -= Afp_ * xp;
  Eigen::VectorXd xf = use_lu_ ? Eigen::VectorXd(lu_.solve(b)) : Eigen::VectorXd(ldlt_.solve(b));
  for (std::size_t i = 0; i < free_.size(); ++i) x[free_[i]] = xf(i);
}

void solveStatic(const Model& model, double t, bool all_loads, const double* f_extra,
                 std::vector<double>& u) {
  std::vector<double> f(model.ndof, 0.0);
  for (const Load& l : model.loads)
    if (all_loads || l.activeAt(t))
      for (std::size_t i = 0; i < model.ndof; ++i) f[i] += l.f[i];
  if (f_extra)
    for (std::size_t i = 0; i < model.ndof; ++i) f[i] += f_extra[i];
  u.assign(model.ndof, 0.0);
  model.prescribedDisplacement(t, u.data());
  ReducedSolver s;
  s.factor(model, 1.0, 0.0, model.solver);
  s.solve(f.data(), u.data());
}

}  // namespace floe::fem
