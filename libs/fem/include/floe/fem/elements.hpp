// Element matrices of small-strain linear elasticity (floe_fem_core).
//
// Hex8: 8-node trilinear hexahedron, Quad4: 4-node bilinear plane-stress quadrilateral with
// thickness; nodes, node order (VTK's) and shape functions are those of floe/cells.hpp, dof
// 3*i+c (hex8) and 2*i+c (quad4).
//
// Formulation::Incompatible adds Wilson's incompatible bending modes P_k = 1 - xi_k^2 with
// Taylor's correction (derivatives from the centre Jacobian J0, scaled by det J0 / det J), so
// the constant-strain patch test is passed for any shape (QM6 / Q6 of Taylor, Beresford and
// Wilson 1976). The extra dofs are condensed statically: K = Kuu - Kua Kaa^-1 Kau. The element
// then represents pure bending of a rectangular element exactly and does not lock.
// Formulation::Full is the plain 2x2(x2)-point element, kept to show shear locking.
#pragma once

#include <array>

#include "floe/cells.hpp"

namespace floe::fem {

enum class ElementType { Hex8, Quad4 };
// The reference cell of an element type.
inline cells::CellType cellType(ElementType t) {
  return t == ElementType::Hex8 ? cells::CellType::Hex8 : cells::CellType::Quad4;
}
enum class Formulation { Incompatible, Full };

struct Material {
  double E = 0;    // Young's modulus [Pa]
  double nu = 0;   // Poisson's ratio
  double rho = 0;  // density [kg/m^3]
  double lame_lambda() const { return E * nu / ((1 + nu) * (1 - 2 * nu)); }
  double lame_mu() const { return E / (2 * (1 + nu)); }
};

// xe: 8 x 3 coordinates; K: 24 x 24 row-major; returns the element volume.
double hex8Stiffness(const double (&xe)[8][3], const Material& m, Formulation f, double* K);
// Lumped (row-sum) mass per node, m_i = rho * integral(N_i dV).
void hex8LumpedMass(const double (&xe)[8][3], double rho, double (&mass)[8]);

// xe: 4 x 2 coordinates; K: 8 x 8 row-major (plane stress, times thickness); returns the area.
double quad4Stiffness(const double (&xe)[4][2], const Material& m, double thickness, Formulation f,
                      double* K);
void quad4LumpedMass(const double (&xe)[4][2], double rho, double thickness, double (&mass)[4]);

}  // namespace floe::fem
