// The deal.II side of floe-fem-dealii: its own mesh (GridGenerator), elements (FE_Q of degree 1
// or 2, three components, on hexahedra; or degree 1 on quadrilaterals for element: quad4, in
// plane stress with the z component constrained), boundary conditions, assembly (stiffness,
// consistent mass, loads, Winkler foundation as a boundary stiffness) and UMFPACK direct solves. Nothing of floe's
// element library is used: the floe::fem::Model passed in only supplies the parsed scene keys,
// the selections, and floe's vertex mesh, whose nodes are the coupling, probe and output points.
//
// This header names no deal.II type (pimpl), so the module and the tests compile without
// deal.II's include paths (deal.II brings parallel HDF5's headers; floe's output uses the
// serial ones).
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include "floe/fem/model.hpp"

namespace floe::fem_dealii {

class DealiiSolver {
 public:
  // Builds everything from the configured model; model.buildMesh() must have run. Throws with
  // the reason where a floe node has no deal.II vertex or a selection is empty.
  DealiiSolver(const floe::fem::Model& model, int degree);
  ~DealiiSolver();
  DealiiSolver(const DealiiSolver&) = delete;
  DealiiSolver& operator=(const DealiiSolver&) = delete;

  std::size_t dofCount() const;
  // The deal.II dof of component c at floe mesh node n: nodeDof(n, c).
  std::size_t nodeDof(std::size_t node, int c) const { return node_dof_[3 * node + c]; }
  // The dof of component c whose support point is x (within the mesh tolerance); -1 for none.
  long long dofAt(const double x[3], int c) const;
  const std::vector<unsigned char>& constrained() const { return constrained_; }
  const std::vector<double>& prescribedVelocity() const { return prescribed_velocity_; }
  const std::vector<int>& component() const { return component_; }
  std::array<double, 3> dofPoint(std::size_t i) const;
  // Largest eigenvalue bound of K_e phi = omega^2 M_e phi over the cells [rad/s].
  double omegaMax() const { return omega_max_; }

  // f = K u (elements and Winkler foundation), f = M v (consistent mass), all dofs.
  void stiffnessTimes(const std::vector<double>& u, std::vector<double>& f) const;
  void massTimes(const std::vector<double>& v, std::vector<double>& f) const;
  // Sum of the loads active at time t (tractions, point forces, gravity), all dofs.
  void externalForce(double t, std::vector<double>& f) const;

  // Factorises A = kc K + mc M with the constrained rows replaced by their diagonal.
  void factor(double kc, double mc);
  // A x = rhs on the free dofs; x: prescribed values in (constrained dofs), solution out.
  void solve(const std::vector<double>& rhs, std::vector<double>& x) const;
  // M a = r on the free dofs, a = 0 on the constrained ones.
  void solveMass(const std::vector<double>& r, std::vector<double>& a);

  // Mean of component `probe_component` of u over the probe face: integral of u_c dA / A with
  // the element's own shape functions (faces only; false when the probe has no face).
  bool probeFaceMean(const std::vector<double>& u, double& mean) const;

 private:
  template <int dim>
  void build(const floe::fem::Model& model, int degree);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::size_t> node_dof_;
  std::vector<unsigned char> constrained_;
  std::vector<double> prescribed_velocity_;
  std::vector<int> component_;
  double omega_max_ = 0;
};

}  // namespace floe::fem_dealii
