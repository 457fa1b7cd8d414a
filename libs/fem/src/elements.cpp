// Eigen 3.4 AVX-512 kernels trip a false -Wmaybe-uninitialized in GCC 12 (Eigen issue 2541).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "floe/fem/elements.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

#include "floe/cells.hpp"

namespace floe::fem {

namespace {

using cells::CellType;

// The nodes and shape functions of the reference cells are floe/cells.hpp's. The 2 x 2 (x 2)
// Gauss points are the nodes' natural coordinates times 1/sqrt(3), in node order.
const auto& kHexXi = cells::reference(CellType::Hex8).xi;
const auto& kQuadXi = cells::reference(CellType::Quad4).xi;
const double kGauss = 1.0 / std::sqrt(3.0);

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat3 = Eigen::Matrix3d;

Mat6 elasticity3d(const Material& m) {
  const double lam = m.lame_lambda(), mu = m.lame_mu();
  Mat6 D = Mat6::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) D(i, j) = lam + (i == j ? 2 * mu : 0.0);
  for (int i = 3; i < 6; ++i) D(i, i) = mu;  // engineering shear strains
  return D;
}

// dN/dxi (3 x 8) at natural coordinates.
Eigen::Matrix<double, 3, 8> hexDShape(double xi, double eta, double zeta) {
  const double x[3] = {xi, eta, zeta};
  double N[cells::kMaxNodes], dN[cells::kMaxNodes][3];
  cells::shape(CellType::Hex8, x, N, dN);
  Eigen::Matrix<double, 3, 8> d;
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k) d(k, i) = dN[i][k];
  return d;
}

// dN/dxi (2 x 4) at natural coordinates.
Eigen::Matrix<double, 2, 4> quadDShape(double xi, double eta) {
  const double x[3] = {xi, eta, 0};
  double N[cells::kMaxNodes], dN[cells::kMaxNodes][3];
  cells::shape(CellType::Quad4, x, N, dN);
  Eigen::Matrix<double, 2, 4> d;
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 2; ++k) d(k, i) = dN[i][k];
  return d;
}

// Strain-displacement rows for one scalar function with gradient g (strains xx yy zz xy yz zx).
template <class B>
void fillB3(B& Bm, int col, const Eigen::Vector3d& g) {
  Bm(0, col) = g(0);
  Bm(1, col + 1) = g(1);
  Bm(2, col + 2) = g(2);
  Bm(3, col) = g(1);
  Bm(3, col + 1) = g(0);
  Bm(4, col + 1) = g(2);
  Bm(4, col + 2) = g(1);
  Bm(5, col) = g(2);
  Bm(5, col + 2) = g(0);
}

}  // namespace

double hex8Stiffness(const double (&xe)[8][3], const Material& m, Formulation f, double* K) {
  Eigen::Matrix<double, 8, 3> X;
  for (int i = 0; i < 8; ++i)
    for (int c = 0; c < 3; ++c) X(i, c) = xe[i][c];
  const Mat6 D = elasticity3d(m);
  const Mat3 J0 = hexDShape(0, 0, 0) * X;  // J_ab = dx_b / dxi_a
  const double det0 = J0.determinant();
  if (!(det0 > 0)) throw std::runtime_error("hex8 element with non-positive volume (node order?)");
  const Mat3 J0inv = J0.inverse();
  Eigen::Matrix<double, 24, 24> Kuu = Eigen::Matrix<double, 24, 24>::Zero();
  Eigen::Matrix<double, 24, 9> Kua = Eigen::Matrix<double, 24, 9>::Zero();
  Eigen::Matrix<double, 9, 9> Kaa = Eigen::Matrix<double, 9, 9>::Zero();
  double volume = 0;
  for (int g = 0; g < 8; ++g) {
    const double xi = kHexXi[g][0] * kGauss, eta = kHexXi[g][1] * kGauss, zeta = kHexXi[g][2] * kGauss;
    const auto dN = hexDShape(xi, eta, zeta);
    const Mat3 J = dN * X;
    const double detJ = J.determinant();
    if (!(detJ > 0)) throw std::runtime_error("hex8 element with non-positive Jacobian");
    const Eigen::Matrix<double, 3, 8> dNdx = J.inverse() * dN;
    Eigen::Matrix<double, 6, 24> B = Eigen::Matrix<double, 6, 24>::Zero();
    for (int i = 0; i < 8; ++i) fillB3(B, 3 * i, dNdx.col(i));
    Kuu.noalias() += detJ * B.transpose() * D * B;
    volume += detJ;
    if (f == Formulation::Incompatible) {
      // P_k = 1 - xi_k^2; dP_k/dx from J0 and scaled by det J0 / det J (Taylor's correction).
      Eigen::Matrix<double, 6, 9> G = Eigen::Matrix<double, 6, 9>::Zero();
      const double nat[3] = {xi, eta, zeta};
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d dP = Eigen::Vector3d::Zero();
        dP(k) = -2 * nat[k];
        fillB3(G, 3 * k, Eigen::Vector3d((det0 / detJ) * (J0inv * dP)));
      }
      Kua.noalias() += detJ * B.transpose() * D * G;
      Kaa.noalias() += detJ * G.transpose() * D * G;
    }
  }
  if (f == Formulation::Incompatible) Kuu.noalias() -= Kua * Kaa.ldlt().solve(Kua.transpose());
  // Symmetrise against round-off.
  for (int i = 0; i < 24; ++i)
    for (int j = 0; j < 24; ++j) K[24 * i + j] = 0.5 * (Kuu(i, j) + Kuu(j, i));
  return volume;
}

void hex8LumpedMass(const double (&xe)[8][3], double rho, double (&mass)[8]) {
  Eigen::Matrix<double, 8, 3> X;
  for (int i = 0; i < 8; ++i)
    for (int c = 0; c < 3; ++c) X(i, c) = xe[i][c];
  for (double& v : mass) v = 0;
  for (int g = 0; g < 8; ++g) {
    const double xi = kHexXi[g][0] * kGauss, eta = kHexXi[g][1] * kGauss, zeta = kHexXi[g][2] * kGauss;
    const double detJ = (hexDShape(xi, eta, zeta) * X).determinant();
    const double x[3] = {xi, eta, zeta};
    double N[cells::kMaxNodes];
    cells::shape(CellType::Hex8, x, N);
    for (int i = 0; i < 8; ++i) mass[i] += rho * N[i] * detJ;
  }
}

double quad4Stiffness(const double (&xe)[4][2], const Material& m, double t, Formulation f,
                      double* K) {
  Eigen::Matrix<double, 4, 2> X;
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 2; ++c) X(i, c) = xe[i][c];
  Eigen::Matrix3d D = Eigen::Matrix3d::Zero();  // plane stress
  const double s = m.E / (1 - m.nu * m.nu);
  D(0, 0) = D(1, 1) = s;
  D(0, 1) = D(1, 0) = s * m.nu;
  D(2, 2) = s * (1 - m.nu) / 2;
  const Eigen::Matrix2d J0 = quadDShape(0, 0) * X;
  const double det0 = J0.determinant();
  if (!(det0 > 0)) throw std::runtime_error("quad4 element with non-positive area (node order?)");
  const Eigen::Matrix2d J0inv = J0.inverse();
  Eigen::Matrix<double, 8, 8> Kuu = Eigen::Matrix<double, 8, 8>::Zero();
  Eigen::Matrix<double, 8, 4> Kua = Eigen::Matrix<double, 8, 4>::Zero();
  Eigen::Matrix<double, 4, 4> Kaa = Eigen::Matrix<double, 4, 4>::Zero();
  double area = 0;
  auto fillB2 = [](auto& Bm, int col, const Eigen::Vector2d& g) {
    Bm(0, col) = g(0);
    Bm(1, col + 1) = g(1);
    Bm(2, col) = g(1);
    Bm(2, col + 1) = g(0);
  };
  for (int g = 0; g < 4; ++g) {
    const double xi = kQuadXi[g][0] * kGauss, eta = kQuadXi[g][1] * kGauss;
    const auto dN = quadDShape(xi, eta);
    const Eigen::Matrix2d J = dN * X;
    const double detJ = J.determinant();
    if (!(detJ > 0)) throw std::runtime_error("quad4 element with non-positive Jacobian");
    const Eigen::Matrix<double, 2, 4> dNdx = J.inverse() * dN;
    Eigen::Matrix<double, 3, 8> B = Eigen::Matrix<double, 3, 8>::Zero();
    for (int i = 0; i < 4; ++i) fillB2(B, 2 * i, dNdx.col(i));
    Kuu.noalias() += t * detJ * B.transpose() * D * B;
    area += detJ;
    if (f == Formulation::Incompatible) {
      Eigen::Matrix<double, 3, 4> G = Eigen::Matrix<double, 3, 4>::Zero();
      const double nat[2] = {xi, eta};
      for (int k = 0; k < 2; ++k) {
        Eigen::Vector2d dP = Eigen::Vector2d::Zero();
        dP(k) = -2 * nat[k];
        fillB2(G, 2 * k, Eigen::Vector2d((det0 / detJ) * (J0inv * dP)));
      }
      Kua.noalias() += t * detJ * B.transpose() * D * G;
      Kaa.noalias() += t * detJ * G.transpose() * D * G;
    }
  }
  if (f == Formulation::Incompatible) Kuu.noalias() -= Kua * Kaa.ldlt().solve(Kua.transpose());
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) K[8 * i + j] = 0.5 * (Kuu(i, j) + Kuu(j, i));
  return area;
}

void quad4LumpedMass(const double (&xe)[4][2], double rho, double t, double (&mass)[4]) {
  for (double& v : mass) v = 0;
  for (int g = 0; g < 4; ++g) {
    const double xi = kQuadXi[g][0] * kGauss, eta = kQuadXi[g][1] * kGauss;
    const double x[3] = {xi, eta, 0};
    double N[cells::kMaxNodes], dN[cells::kMaxNodes][3];
    cells::shape(CellType::Quad4, x, N, dN);
    double J[2][2] = {{0, 0}, {0, 0}};
    for (int i = 0; i < 4; ++i) {
      for (int c = 0; c < 2; ++c) {
        J[0][c] += dN[i][0] * xe[i][c];
        J[1][c] += dN[i][1] * xe[i][c];
      }
    }
    const double detJ = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    for (int i = 0; i < 4; ++i) mass[i] += rho * t * N[i] * detJ;
  }
}

}  // namespace floe::fem
