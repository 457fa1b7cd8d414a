// Ship-ice physics of the PD module (paper section 5.1.2-5.1.3, docs/ship.md):
//  - gravity and buoyancy per particle (eq. 19-21), scene key `water`;
//  - particle-triangle contact with a rigid hull (eq. 22-28) plus Coulomb friction, active only
//    when the scene feeds the adopted mesh `hull` (scene key `contact` sets its parameters).
//
// Units. The PD equation of motion is rho u'' = f with f a force density [N/m^3]. Eq. 28 is
// written like a bond force with coefficient c_sh [N/m^6]: we read it as a short-range bond of
// the particle (volume V) with the triangle's surface seen as a particle of the same volume, so
// the force density on the particle is c_sh (1 - s/r) V [N/m^3] and the contact force on the
// particle is F = c_sh (1 - s/r) V^2 [N] along the triangle's outward normal (s: signed
// distance of the particle centre from the triangle's plane, contact for -r < s < r,
// r = radius_factor dx, default dx/2). The hull gets exactly -F, spread to the triangle's
// vertices with the barycentric weights of the projection Q.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "floe/cell_grid.hpp"
#include "floe/module.hpp"
#include "floe/params.hpp"
#include "pd_model.hpp"

namespace floe {
class CheckpointWriter;
class CheckpointReader;
}  // namespace floe

namespace floe::pd {

struct WaterOptions {
  bool on = false;
  double density = 1025.0;  // rho_w [kg/m^3]
  double gravity = 9.81;    // g [m/s^2]
  double level = std::numeric_limits<double>::quiet_NaN();  // z_w [m]; NaN: floating equilibrium
  // Quadratic drag of still water on the immersed part of each particle (not in the paper):
  // f = -1/2 rho_w C_d |v| v (l_w / d) / d [N/m^3], a cube face d^2 per particle. 0: off.
  double drag_coefficient = 0.0;
};

struct ContactOptions {
  bool configured = false;    // the scene has a `contact` section
  double csh_factor = 5.0;    // c_sh = csh_factor * c (paper: 5)
  double friction = 0.15;     // Coulomb mu (Table 2)
  double radius_factor = 0.5; // r = radius_factor * dx (paper: 1/2)
  // Crushing at the contact (not in the paper; 0: off, eq. 28 alone): the normal force on a
  // particle is at most crushing_pressure * V / (2 r), the pressure over the particle's share of
  // the hull surface in the contact band |s| < r (band volume 2 r per unit area, V per particle),
  // so the hull's load while the ice crushes is crushing_pressure times the hull area inside the
  // ice, whatever dx is. Particles the hull overruns (s < -r) are crushed ice: no force.
  double crushing_pressure = 0.0;  // [Pa]
  // What fails at the contact (with crushing_pressure > 0). false (`crushing_failure: bonds`,
  // default): the contacted particles' bonds fail by the bond law, as anywhere. true (`contact`):
  // a particle in contact with the hull keeps its bonds (the crushing limit is its only failure)
  // until the hull overruns it (its centre passes r behind the face it touched); then it is
  // crushed ice: all its bonds break (Model::setUnbreakable, Model::crushParticles).
  bool crushing_at_contact = false;
};

WaterOptions parseWater(const floe::Params& p);
ContactOptions parseContact(const floe::Params& p);

class ShipIce {
 public:
  WaterOptions water;
  ContactOptions contact;

  // After Model::build: reference data of the particles, the waterline, the particle grid.
  void setup(const Model& m);
  bool active() const { return water.on || hull_on_; }
  bool hullOn() const { return hull_on_; }
  // Stable dt of the contact spring (+inf without a `contact` section or hull).
  double stableTimeStep(const Model& m) const;
  // The adopted hull mesh (tri3 cells); positions are then updated by setHullPositions.
  void adoptHull(const floe::CouplingMesh& mesh);
  floe::CouplingMesh hullMesh() const;
  void setHullPositions(std::span<const double> values);
  void hullForce(std::span<double> values) const;
  void setDt(double dt) { dt_ = dt; }
  // Adds the water and contact force densities to f (Model::external_forces).
  void apply(const Model& m, std::array<std::vector<double>, 3>& f);
  void scalars(floe::Scalars& out) const;
  void results(std::map<std::string, double>& r) const;
  double waterLevel() const { return zw_; }
  std::int64_t contactPairs() const { return contacts_; }  // of the last step
  // `crushing_failure: contact`: the sites in contact in the last step (their bonds do not
  // fail in the next) and those the hull overran in it (to be crushed).
  const std::vector<std::uint32_t>& crushingSites() const { return crush_sites_; }
  const std::vector<std::uint32_t>& overrunSites() const { return overrun_sites_; }
  // Restart: hull positions and velocities, reactions, diagnostics (after adoptHull/setDt).
  void saveState(floe::CheckpointWriter& w) const;
  void restoreState(const floe::CheckpointReader& r);

 private:
  void applyWater(const Model& m, std::array<std::vector<double>, 3>& f);
  // Hull contact (eq. 22-28), in steps: the search box, the active triangles and their grid,
  // then per particle-triangle pair the contact point and the contact law.
  struct ContactLaw {
    double r = 0;                // contact radius [m]
    double csh = 0;              // c_sh of eq. 28 [N/m^6]
    double mu = 0;               // Coulomb friction coefficient
    double mass = 0;             // particle mass [kg]
    double crushing_force = 0;   // normal force cap [N]; 0: none
  };
  struct ContactPoint {
    std::int64_t v[3];           // hull vertices A, B, C (outward orientation)
    double dir[3];               // unit direction of the force on the particle
    double dist;                 // distance along dir (signed on the face)
    double w[3];                 // barycentric weights of A, B, C of the contact point
  };
  void applyContact(const Model& m, std::array<std::vector<double>, 3>& f);
  std::array<double, 3> maxDisplacement(const Model& m) const;
  bool findActiveTriangles(const std::array<double, 3>& ilo, const std::array<double, 3>& ihi, double r,
                           std::array<double, 3>& glo, std::array<double, 3>& ghi);
  void buildTriangleGrid(const std::array<double, 3>& glo, const std::array<double, 3>& ghi, double r);
  void contactParticles(const Model& m, std::array<std::vector<double>, 3>& f, const ContactLaw& law,
                        const std::array<double, 3>& um, const std::array<double, 3>& glo,
                        const std::array<double, 3>& ghi);
  bool contactPoint(const double* p, std::uint32_t t, double r, ContactPoint& c) const;
  void applyContactLaw(const ContactLaw& law, const std::array<std::vector<double>, 3>& vel, std::uint32_t g,
                       std::uint32_t t, const ContactPoint& c, double* const F[3]);
  // `crushing_failure: contact`: the last step's contact sites not in contact now that lie r or
  // more behind the face they touched (projection inside it) become overrun_sites_.
  void findOverrun(const Model& m, double r);

  double dx_ = 0, V_ = 0, rho_ = 0, c_ = 0, dt_ = 0;
  double zw_ = std::numeric_limits<double>::quiet_NaN();
  double buoy_z_ = 0;  // net gravity + buoyancy of the last step [N]
  std::vector<std::uint32_t> sites_;  // real (not embedded) particles
  std::vector<double> ref_[3];        // their reference positions
  std::array<double, 3> lo_{0, 0, 0}, hi_{0, 0, 0};  // reference bounding box of the sites

  CellGrid pgrid_;  // static grid of the particles (indices into sites_) by reference position

  // Hull.
  bool hull_on_ = false, have_prev_ = false;
  std::vector<double> hx_, hprev_, hvel_;   // vertex positions (t_n, t_{n-1}), velocities
  std::vector<std::int64_t> tris_;
  std::vector<double> vforce_;              // reaction on the vertices [N]
  bool flip_ = false;                       // triangles clockwise seen from outside
  std::vector<std::uint32_t> vowner_;       // per vertex: the triangle that handles its region

  // Per step: active triangles, their grid, normals.
  std::vector<std::uint32_t> act_;
  CellGrid tgrid_;
  std::vector<double> tn_;  // unit outward normal per triangle (3 each)

  // Diagnostics of the last step.
  std::array<double, 3> fsum_{0, 0, 0};  // sum of contact forces on the particles [N]
  std::int64_t contacts_ = 0, candidates_ = 0, max_candidates_ = 0;
  double max_force_ = 0;
  std::int64_t crushing_ = 0;       // pairs at the crushing limit, last step
  double max_crushing_area_ = 0;    // largest crushing area over the run [m^2]
  double crushing_area_ = 0;        // a particle's share V / (2 r) of the hull surface [m^2]
  // `crushing_failure: contact`: the sites in contact (this step) and a triangle each touched;
  // those of the step before; the overrun sites of this step; per site 1 = in contact this step.
  std::vector<std::uint32_t> crush_sites_, crush_tris_, prev_crush_sites_, prev_crush_tris_, overrun_sites_;
  std::vector<std::uint8_t> crushing_now_;
  std::int64_t overrun_total_ = 0;  // particles crushed by overrun over the run
};

}  // namespace floe::pd
