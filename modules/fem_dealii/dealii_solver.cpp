#include "dealii_solver.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include <deal.II/base/point.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

namespace floe::fem_dealii {

using dealii::Point;
using dealii::types::global_dof_index;

// What the solves need after the build; the triangulation, finite element and dof handler live
// only in build<dim>() (3D hexahedra, or 2D quadrilaterals in plane stress).
struct DealiiSolver::Impl {
  std::size_t n_dofs = 0;
  dealii::SparsityPattern pattern;
  dealii::SparseMatrix<double> K, M, A, Mc;  // A: system, Mc: mass; both with constrained rows replaced
  dealii::SparseDirectUMFPACK solver, mass_solver;
  std::vector<double> diag;                  // A's kept diagonal of the constrained rows
  bool mass_factored = false;
  std::vector<std::array<double, 3>> support;  // support point per dof (z of the plane in 2D)
  struct Load { dealii::Vector<double> f; double until; };
  std::vector<Load> loads;
  dealii::Vector<double> probe_weight;       // integral of phi_i,c dA / A over the probe face
  bool has_probe_face = false;
  // Support points by position (rounded to the mesh tolerance): the dof of each component.
  struct KeyHash {
    std::size_t operator()(const std::array<long long, 3>& k) const {
      return std::hash<long long>()(k[0] * 73856093LL ^ k[1] * 19349663LL ^ k[2] * 83492791LL);
    }
  };
  double tol = 0;
  std::unordered_map<std::array<long long, 3>, std::array<long long, 3>, KeyHash> at;
  std::array<long long, 3> key(const double* x) const {
    return {std::llround(x[0] / tol), std::llround(x[1] / tol), std::llround(x[2] / tol)};
  }
  // The dofs at x, searching the neighbouring keys too (rounding may put a coordinate one off).
  std::array<long long, 3> find(const double* x) const {
    const std::array<long long, 3> k = key(x);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = at.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it != at.end()) return it->second;
        }
    return {-1, -1, -1};
  }
  mutable dealii::Vector<double> a, b;       // work vectors
};

namespace {

// A point of a dim-dimensional mesh as floe's 3 coordinates (z0: the plane of a 2D mesh).
template <int dim>
std::array<double, 3> coords(const Point<dim>& p, double z0) {
  std::array<double, 3> x{0, 0, z0};
  for (int a = 0; a < dim; ++a) x[a] = p[a];
  return x;
}

// The faces of a cell (edges in 2D) that lie on a selection's face plane with their centre in
// its box: the same rule as floe::fem::faceNodeAreas (every vertex on the plane, centroid in
// the box).
template <int dim, class Cell>
bool faceSelected(const floe::fem::Mesh& mesh, const floe::fem::Selection& sel, const Cell& cell, unsigned f,
                  double z0) {
  if (sel.face_axis < 0 || !cell->face(f)->at_boundary()) return false;
  double c[3] = {0, 0, 0};
  const unsigned nv = cell->face(f)->n_vertices();
  for (unsigned v = 0; v < nv; ++v) {
    const std::array<double, 3> x = coords<dim>(cell->face(f)->vertex(v), z0);
    if (!floe::fem::onSelectionFace(mesh, sel, x.data())) return false;
    for (int a = 0; a < 3; ++a) c[a] += x[a] / nv;
  }
  return floe::fem::inSelectionBox(mesh, sel, c);
}

bool pointSelected(const floe::fem::Mesh& mesh, const floe::fem::Selection& sel, const std::array<double, 3>& x) {
  if (sel.empty()) return false;
  return floe::fem::onSelectionFace(mesh, sel, x.data()) && floe::fem::inSelectionBox(mesh, sel, x.data());
}

// Replaces the constrained rows of S by their diagonal (zero elsewhere), returns the diagonals.
std::vector<double> keepDiagonal(dealii::SparseMatrix<double>& S, const std::vector<unsigned char>& constrained) {
  std::vector<double> d(S.m(), 0.0);
  for (std::size_t i = 0; i < S.m(); ++i) {
    if (!constrained[i]) continue;
    for (auto it = S.begin(i); it != S.end(i); ++it)
      if (it->column() != i) it->value() = 0.0;
    double& dii = S.diag_element(i);
    if (!(dii != 0)) dii = 1.0;
    d[i] = dii;
  }
  return d;
}

// Largest eigenvalue of K x = lambda M x (one cell; M positive definite): power iteration on
// M^-1 K with the Rayleigh quotient, to a relative change below 1e-12.
double largestEigenvalue(const dealii::FullMatrix<double>& K, const dealii::FullMatrix<double>& M) {
  const unsigned n = K.m();
  dealii::FullMatrix<double> Minv(M);
  Minv.gauss_jordan();
  dealii::FullMatrix<double> B(n, n);
  Minv.mmult(B, K);
  dealii::Vector<double> x(n), y(n), Kx(n), Mx(n);
  for (unsigned i = 0; i < n; ++i) x(i) = 1.0 + 0.37 * std::sin(1.0 + i);  // not orthogonal to any mode
  double lambda = 0;
  for (int it = 0; it < 20000; ++it) {
    B.vmult(y, x);
    y /= y.linfty_norm();
    K.vmult(Kx, y);
    M.vmult(Mx, y);
    const double l = (y * Kx) / (y * Mx);
    x = y;
    if (it > 10 && std::abs(l - lambda) <= 1e-12 * l) return l;
    lambda = l;
  }
  return lambda;
}

}  // namespace

DealiiSolver::DealiiSolver(const floe::fem::Model& model, int degree) : impl_(std::make_unique<Impl>()) {
  if (model.type == floe::fem::ElementType::Hex8) build<3>(model, degree);
  else build<2>(model, degree);
}

// 3D: FESystem(FE_Q(degree), 3). 2D (element: quad4): the plate in plane stress, thickness t,
// in the plane z = z0 of floe's mesh: FESystem(FE_Q(degree), 3) on quadrilaterals, whose third
// component (z) is constrained to zero everywhere, so that every dof vector has floe's three
// components per point as in 3D (floe-fem's 2D fields and coupling values carry z = 0 too).
template <int dim>
void DealiiSolver::build(const floe::fem::Model& model, int degree) {
  using namespace dealii;
  const floe::fem::Mesh& mesh = model.mesh;
  Impl& d = *impl_;
  Triangulation<dim> tria;
  const FESystem<dim> fe(FE_Q<dim>(static_cast<unsigned>(degree)), 3);
  const MappingQ<dim> mapping(1);
  DoFHandler<dim> dofs;
  const double z0 = dim == 2 && !model.boxes.empty() ? model.boxes[0].origin[2] : 0.0;
  const double t = dim == 2 ? model.thickness : 1.0;  // thickness [m]; the integrals per unit t in 2D

  // The mesh: one subdivided box per scene box, joined where vertices coincide (deal.II's own
  // merge, with floe's node tolerance: a conforming join, as floe-fem's).
  const double tol = mesh.tolerance();
  {
    std::vector<Triangulation<dim>> parts(model.boxes.size());
    for (std::size_t i = 0; i < model.boxes.size(); ++i) {
      const auto& bx = model.boxes[i];
      std::vector<unsigned> rep(dim);
      Point<dim> p0, p1;
      for (int a = 0; a < dim; ++a) {
        rep[a] = static_cast<unsigned>(bx.divisions[a]);
        p0[a] = bx.origin[a];
        p1[a] = bx.origin[a] + bx.size[a];
      }
      GridGenerator::subdivided_hyper_rectangle(parts[i], rep, p0, p1);
    }
    if (parts.size() == 1) {
      tria.copy_triangulation(parts[0]);
    } else {
      std::vector<const Triangulation<dim>*> ptrs;
      for (const auto& part : parts) ptrs.push_back(&part);
      GridGenerator::merge_triangulations(ptrs, tria, tol);
    }
  }
  dofs.reinit(tria);
  dofs.distribute_dofs(fe);
  const std::size_t n = dofs.n_dofs();
  d.n_dofs = n;
  {
    std::vector<Point<dim>> support(n);
    DoFTools::map_dofs_to_support_points(mapping, dofs, support);
    d.support.resize(n);
    for (std::size_t i = 0; i < n; ++i) d.support[i] = coords<dim>(support[i], z0);
  }
  component_.assign(n, 0);
  const unsigned dpc = fe.n_dofs_per_cell();
  std::vector<int> comp(dpc);
  for (unsigned i = 0; i < dpc; ++i) comp[i] = static_cast<int>(fe.system_to_component_index(i).first);
  std::vector<global_dof_index> ld(dpc);
  for (const auto& cell : dofs.active_cell_iterators()) {
    cell->get_dof_indices(ld);
    for (unsigned i = 0; i < dpc; ++i) component_[ld[i]] = comp[i];
  }

  // floe's vertex mesh -> deal.II dofs, by position (the vertices of both meshes are
  // origin + size * i / divisions; matched within the mesh tolerance).
  {
    d.tol = tol;
    for (std::size_t i = 0; i < n; ++i) {
      const double* x = d.support[i].data();
      auto& slot = d.at.try_emplace(d.key(x), std::array<long long, 3>{-1, -1, -1}).first->second;
      slot[component_[i]] = static_cast<long long>(i);
    }
    node_dof_.assign(mesh.nodeCount() * 3, 0);
    for (std::size_t nd = 0; nd < mesh.nodeCount(); ++nd) {
      const double* x = &mesh.x[3 * nd];
      const std::array<long long, 3> hit = d.find(x);
      if (hit[0] < 0 || hit[1] < 0 || hit[2] < 0) {
        const std::string buf = fmt::format(
            "fem_dealii: floe mesh node {} at ({:.9g}, {:.9g}, {:.9g}) m has no deal.II vertex", nd, x[0], x[1], x[2]);
        throw std::runtime_error(buf);
      }
      for (int c = 0; c < 3; ++c) node_dof_[3 * nd + c] = static_cast<std::size_t>(hit[c]);
    }
  }

  // Constraints: every dof whose support point is selected (Q2: edge and face midpoints too).
  constrained_.assign(n, 0);
  prescribed_velocity_.assign(n, 0.0);
  for (const auto& f : model.fixes())
    for (std::size_t i = 0; i < n; ++i)
      if (f.comp[component_[i]] && pointSelected(mesh, f.sel, d.support[i])) {
        constrained_[i] = 1;
        prescribed_velocity_[i] = f.vel[component_[i]];
      }
  if (dim == 2)
    for (std::size_t i = 0; i < n; ++i)
      if (component_[i] == 2) {  // the plane's z: zero, whatever a velocity BC gives it
        constrained_[i] = 1;
        prescribed_velocity_[i] = 0.0;
      }

  DynamicSparsityPattern dsp(n);
  DoFTools::make_sparsity_pattern(dofs, dsp);
  d.pattern.copy_from(dsp);
  d.K.reinit(d.pattern);
  d.M.reinit(d.pattern);

  // Linear elasticity: K_ij = integral of lambda div(phi_i) div(phi_j) + 2 mu eps(phi_i) : eps(phi_j),
  // M_ij = integral of rho phi_i . phi_j (the z component's mass too in 2D, for the eigenvalue
  // bound; its rows are constrained); Gauss rule of degree + 1 points per direction. Plane
  // stress (2D): lambda* = E nu / (1 - nu^2), every integral times the thickness t.
  const double E = model.material.E, nu = model.material.nu, rho = model.material.rho;
  const double mu = E / (2 * (1 + nu));
  const double lambda = dim == 3 ? E * nu / ((1 + nu) * (1 - 2 * nu)) : E * nu / (1 - nu * nu);
  const QGauss<dim> quad(static_cast<unsigned>(degree + 1));
  const QGauss<dim - 1> face_quad(static_cast<unsigned>(degree + 1));
  FEValues<dim> fv(mapping, fe, quad, update_values | update_gradients | update_JxW_values);
  FEFaceValues<dim> ffv(mapping, fe, face_quad, update_values | update_JxW_values);
  const FEValuesExtractors::Vector disp(0);  // the dim in-plane components
  FullMatrix<double> Ke(dpc, dpc), Me(dpc, dpc);
  Vector<double> ge(dpc);
  Vector<double> gravity_load(n);
  const bool has_gravity = model.gravity[0] != 0 || model.gravity[1] != 0 || model.gravity[2] != 0;
  Tensor<1, dim> g;
  for (int a = 0; a < dim; ++a) g[a] = model.gravity[a];
  std::vector<SymmetricTensor<2, dim>> eps(dpc);
  std::vector<double> div(dpc), phi(dpc);
  // Eigenvalue bound of each distinct cell shape (a structured box has one per box).
  std::map<std::vector<long long>, double> shapes;
  for (const auto& cell : dofs.active_cell_iterators()) {
    fv.reinit(cell);
    Ke = 0;
    Me = 0;
    ge = 0;
    for (unsigned q = 0; q < quad.size(); ++q) {
      const double w = fv.JxW(q) * t;
      for (unsigned i = 0; i < dpc; ++i) {
        eps[i] = fv[disp].symmetric_gradient(i, q);
        div[i] = fv[disp].divergence(i, q);
        phi[i] = fv.shape_value(i, q);  // of component comp[i] (FE_Q^3: primitive)
      }
      for (unsigned i = 0; i < dpc; ++i) {
        for (unsigned j = 0; j < dpc; ++j) {
          Ke(i, j) += (lambda * div[i] * div[j] + 2 * mu * (eps[i] * eps[j])) * w;
          if (comp[i] == comp[j]) Me(i, j) += rho * phi[i] * phi[j] * w;
        }
        if (has_gravity && comp[i] < dim) ge(i) += rho * g[comp[i]] * phi[i] * w;
      }
    }
    cell->get_dof_indices(ld);
    d.K.add(ld, Ke);
    d.M.add(ld, Me);
    if (has_gravity)
      for (unsigned i = 0; i < dpc; ++i) gravity_load(ld[i]) += ge(i);
    std::vector<long long> shape;
    for (unsigned v = 1; v < cell->n_vertices(); ++v)
      for (int a = 0; a < dim; ++a) shape.push_back(std::llround((cell->vertex(v)[a] - cell->vertex(0)[a]) / tol));
    if (!shapes.count(shape)) shapes[shape] = largestEigenvalue(Ke, Me);
  }
  double w2 = 0;
  for (const auto& s : shapes) w2 = std::max(w2, s.second);

  // Boundary terms: tractions (f_i = integral of t . phi_i dA; `total` divided by the face's
  // area), the Winkler foundation (K_ij += integral of k phi_i,c phi_j,c dA) and the probe face.
  auto faceIntegral = [&](const floe::fem::Selection& sel, auto&& perFace) {
    for (const auto& cell : dofs.active_cell_iterators())
      for (unsigned f : cell->face_indices())
        if (faceSelected<dim>(mesh, sel, cell, f, z0)) {
          ffv.reinit(cell, f);
          cell->get_dof_indices(ld);
          perFace();
        }
  };
  double wk = 0;
  for (const auto& wkl : model.winklers()) {
    faceIntegral(wkl.sel, [&] {
      Ke = 0;
      for (unsigned q = 0; q < face_quad.size(); ++q)
        for (unsigned i = 0; i < dpc; ++i)
          for (unsigned j = 0; j < dpc; ++j)
            Ke(i, j) += wkl.k * ffv.shape_value_component(i, q, wkl.comp) * ffv.shape_value_component(j, q, wkl.comp) *
                        ffv.JxW(q) * t;
      d.K.add(ld, Ke);
    });
    wk = std::max(wk, 2 * wkl.k / (rho * model.mesh.min_edge));  // a face node's spring over its mass, lumped: 2k / (rho h)
  }
  omega_max_ = std::sqrt(w2 + wk);

  for (const auto& fo : model.forces()) {
    Impl::Load l{Vector<double>(n), fo.until};
    if (fo.traction) {
      double area = 0;
      faceIntegral(fo.sel, [&] {
        for (unsigned q = 0; q < face_quad.size(); ++q) area += ffv.JxW(q) * t;
      });
      if (!(area > 0)) throw std::runtime_error("fem_dealii: traction: the selected face is empty");
      std::array<double, 3> tr{fo.value[0], fo.value[1], fo.value[2]};
      if (fo.total)
        for (double& c : tr) c /= area;
      faceIntegral(fo.sel, [&] {
        for (unsigned q = 0; q < face_quad.size(); ++q)
          for (unsigned i = 0; i < dpc; ++i) l.f(ld[i]) += tr[comp[i]] * ffv.shape_value(i, q) * ffv.JxW(q) * t;
      });
    } else {
      // Point forces on floe's nodes (the vertices), as floe-fem applies them.
      const auto nodes = floe::fem::selectNodes(mesh, fo.sel);
      if (nodes.empty()) throw std::runtime_error("fem_dealii: forces: the selected node set is empty");
      for (std::int64_t nd : nodes)
        for (int c = 0; c < 3; ++c)
          l.f(nodeDof(static_cast<std::size_t>(nd), c)) += fo.total ? fo.value[c] / double(nodes.size()) : fo.value[c];
    }
    d.loads.push_back(std::move(l));
  }
  if (has_gravity) d.loads.push_back({gravity_load, std::numeric_limits<double>::infinity()});

  if (model.has_probe && model.probeSelection().face_axis >= 0) {
    d.probe_weight.reinit(n);
    double area = 0;
    faceIntegral(model.probeSelection(), [&] {
      for (unsigned q = 0; q < face_quad.size(); ++q) {
        area += ffv.JxW(q) * t;
        for (unsigned i = 0; i < dpc; ++i)
          d.probe_weight(ld[i]) += ffv.shape_value_component(i, q, model.probe_component) * ffv.JxW(q) * t;
      }
    });
    if (!(area > 0)) throw std::runtime_error("fem_dealii: probe: the selected face is empty");
    d.probe_weight /= area;
    d.has_probe_face = true;
  }
  d.a.reinit(n);
  d.b.reinit(n);
}

template void DealiiSolver::build<2>(const floe::fem::Model&, int);
template void DealiiSolver::build<3>(const floe::fem::Model&, int);

DealiiSolver::~DealiiSolver() = default;

std::size_t DealiiSolver::dofCount() const { return impl_->n_dofs; }

long long DealiiSolver::dofAt(const double x[3], int c) const { return impl_->find(x)[c]; }

std::array<double, 3> DealiiSolver::dofPoint(std::size_t i) const {
  return impl_->support[i];
}

void DealiiSolver::stiffnessTimes(const std::vector<double>& u, std::vector<double>& f) const {
  std::copy(u.begin(), u.end(), impl_->a.begin());
  impl_->K.vmult(impl_->b, impl_->a);
  f.assign(impl_->b.begin(), impl_->b.end());
}

void DealiiSolver::massTimes(const std::vector<double>& v, std::vector<double>& f) const {
  std::copy(v.begin(), v.end(), impl_->a.begin());
  impl_->M.vmult(impl_->b, impl_->a);
  f.assign(impl_->b.begin(), impl_->b.end());
}

void DealiiSolver::externalForce(double t, std::vector<double>& f) const {
  f.assign(dofCount(), 0.0);
  for (const auto& l : impl_->loads)
    if (t < l.until)
      for (std::size_t i = 0; i < f.size(); ++i) f[i] += l.f(i);
}

void DealiiSolver::factor(double kc, double mc) {
  Impl& d = *impl_;
  d.A.reinit(d.pattern);
  d.A.copy_from(d.K);
  d.A *= kc;
  if (mc != 0) d.A.add(mc, d.M);
  d.diag = keepDiagonal(d.A, constrained_);
  d.solver.initialize(d.A);
}

void DealiiSolver::solve(const std::vector<double>& rhs, std::vector<double>& x) const {
  Impl& d = *impl_;
  for (std::size_t i = 0; i < rhs.size(); ++i) d.b(i) = constrained_[i] ? d.diag[i] * x[i] : rhs[i];
  d.solver.solve(d.b);
  x.assign(d.b.begin(), d.b.end());
}

void DealiiSolver::solveMass(const std::vector<double>& r, std::vector<double>& a) {
  Impl& d = *impl_;
  if (!d.mass_factored) {
    d.mass_factored = true;
    d.Mc.reinit(d.pattern);
    d.Mc.copy_from(d.M);
    keepDiagonal(d.Mc, constrained_);  // the right-hand side is 0 there: a = 0
    d.mass_solver.initialize(d.Mc);
  }
  for (std::size_t i = 0; i < r.size(); ++i) d.b(i) = constrained_[i] ? 0.0 : r[i];
  d.mass_solver.solve(d.b);
  a.assign(d.b.begin(), d.b.end());
}

bool DealiiSolver::probeFaceMean(const std::vector<double>& u, double& mean) const {
  if (!impl_->has_probe_face) return false;
  double s = 0;
  for (std::size_t i = 0; i < u.size(); ++i) s += impl_->probe_weight(i) * u[i];
  mean = s;
  return true;
}

}  // namespace floe::fem_dealii
