// Bond-based PMB peridynamics on a regular lattice (paper eq. 1-5, 10-18).
//
// Data layout (the kernel's whole design):
//  - every per-particle array lives on a padded lattice (nx+2p) x (ny+2p) x (nz+2p) (2D: nz = 1,
//    no z padding), p = stencil radius in cells, x fastest: particles are in spatial order and
//    the neighbour k of site g is site g + offset[k] (a fixed lattice stencil, no per-bond index
//    or length storage, no bounds checks);
//  - lattice sites that hold no particle (padding, holes) simply have their bonds absent: the
//    bond state is one bit per (site, stencil offset), stored word-major (bits[w * sites + g]),
//    so existence, pre-cracks and breakage are all the same bit mask;
//  - only runs of existing sites along x ("rows") are processed; OpenMP over rows, each particle
//    sums its own bonds in stencil order, so results are bitwise identical for any thread count;
//  - reductions (energies, ADR sums) are accumulated per row and summed in row order.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "bond_law.hpp"

namespace floe {
class CheckpointWriter;
class CheckpointReader;
}  // namespace floe

namespace floe::pd {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Box {
  std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
  bool contains(const std::array<double, 3>& x, double tol) const {
    for (int d = 0; d < 3; ++d)
      if (x[d] < lo[d] - tol || x[d] > hi[d] + tol) return false;
    return true;
  }
};

enum class BcType { Fixed, Velocity, Displacement };

struct BoundaryRegion {
  Box box;
  BcType type = BcType::Fixed;
  std::array<double, 3> value{0, 0, 0};  // velocity [m/s] or displacement [m]
  unsigned components = 7;               // bit d: component d is prescribed
};

struct VectorRegion {
  Box box;
  std::array<double, 3> value{0, 0, 0};
};

struct CrackSegment {  // 2D pre-crack: bonds crossing the segment are removed
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

struct CrackPlane {  // 3D pre-crack: parallelogram origin + u a + v b, u, v in [0, 1]
  std::array<double, 3> origin{0, 0, 0}, a{0, 0, 0}, b{0, 0, 0};
};

struct Config {
  int dimension = 3;             // 2: plane stress, 3: solid
  double dx = 0;                 // lattice spacing [m]
  double horizon_factor = 3.0;   // m: horizon delta = m dx
  double thickness = 0;          // 2D plate thickness t [m]
  std::array<double, 3> origin{0, 0, 0};  // lattice sites at origin + (i + 1/2) dx
  double youngs_modulus = 0;     // E [Pa]
  double poissons_ratio = 0.25;  // nu (bond-based PMB: 1/4 in 3D, 1/3 in 2D plane stress)
  double density = 0;            // rho [kg/m^3]
  double critical_stretch = kInf;     // s0 (eq. 4); inf: no failure
  double compressive_factor = kInf;   // |s_c| = k s0; inf: no compressive failure
  double flexural_strength = 0;       // > 0: s0 from the sheet's flexural strength [Pa] (PdModule::setup)
  double compressive_strength = 0;    // > 0: |s_c| = sigma_c / E [Pa] instead of k s0 (Pmb::make)
  bool surface_correction = true;     // Madenci & Oterkus energy method
  // Stiffness factor of the bonds between a real and an embedded particle (PD-FEM coupling):
  // 1 = full bonds (the paper); 0.5 = only the real particle's half of the bond energy, since
  // the FEM already carries the material around the embedded points (no double counting).
  double embedded_bond_weight = 1.0;
  int surface_correction_iterations = 4;  // 1: Madenci & Oterkus; more: self-consistent rescaling
  bool partial_volume_moments = true; // edge partial volumes by moment matching (else linear); scene key partial_volume
  std::vector<Box> regions, holes, embedded;
  std::vector<CrackSegment> crack_segments;
  std::vector<CrackPlane> crack_planes;
  std::vector<BoundaryRegion> boundary;
  std::vector<VectorRegion> body_force;        // [N/m^3]
  std::vector<VectorRegion> initial_velocity;  // [m/s]
  bool adr = false;     // adaptive dynamic relaxation instead of physical dynamics
  bool energy = true;   // compute the strain energy (scalars, guard) on the steps that ask for it
  // `precision: mixed`: the bond arithmetic in float (eta, stretch, failure test, bond force);
  // u, v, f, the sums over the bonds and the integration stay double (pd_kernel.cpp).
  bool mixed_precision = false;
};

// The bond law of cfg (bond_law.hpp): micromodulus, critical stretch, compressive limit.
BondLaw bondLaw(const Config& cfg);

// The lattice sheet in pure cylindrical bending (a 3D model whose particles form a sheet of
// uniform thickness, e.g. level ice): Model::sheetBending, docs/pd.md "A thin sheet in bending".
struct SheetBending {
  double thickness = 0;          // h = layers x dx [m]
  int layers = 0;
  double stiffness = 0;          // D_pd [N m]: energy per area of the imposed curvature = 1/2 D_pd kappa^2
  double plate_stiffness = 0;    // D = E h^3 / (12 (1 - nu^2)) [N m]
  double stretch_per_curvature = 0;  // largest bond stretch / kappa [m]: the outermost layer's bonds
  // Bending moment per width at which the first bond reaches s0, as a fibre stress
  // 6 M_f / h^2 [Pa] (the flexural strength's definition in a beam test); inf without failure.
  double flexural_strength = kInf;
};

struct StepSums {
  double kinetic = 0, strain = 0;
  // Whether `strain` is this step's (Config::energy and the step asked for it); otherwise it
  // holds the last computed value (0 before the first).
  bool strain_computed = false;
  // Kinetic energy of the integrated mass: = kinetic (physical density); ADR: with the fictitious
  // density lambda, the mass the damped iteration actually moves (energy-balance guard).
  double kinetic_mass = 0;
  // Work [J] done on the particles in this step by every force that is not a bond force: body
  // forces, external_forces (contact, water), the prescribed boundary motion (-f_bond . du on the
  // prescribed components) and the embedded (coupling) particles' motion (-f_bond . du), over
  // [t_{n-1}, t_n] (trapezoidal: consistent with the kinetic and strain energy at t_n).
  double work = 0;
  // Kinetic energy the non-bond forces of this step alone would give the particles at rest,
  // 1/2 dt^2 sum |f_ext V|^2 / m [J]: the energy at t_n already holds half of step n's kick,
  // before any work is counted for it (the guard's floor for a sudden load, e.g. a first contact).
  double impulse = 0;
  double adr_num = 0, adr_den = 0;
  std::array<double, 3> boundary_force{0, 0, 0};
  std::int64_t broken = 0;  // directed bonds broken in this step
};

// Wall time [s] spent in each phase of Model::step since build (diagnostics: floe-bench pd's
// JSON, floe-pd's time_*_s summary keys, docs/performance.md).
struct PhaseTimes {
  double force_s = 0;     // bond forces (the kernel)
  double external_s = 0;  // external_forces (contact, water, short-range forces)
  double update_s = 0;    // body forces, energy-balance work and the integration
  std::uint64_t steps = 0;
};

class Model {
 public:
  void build(const Config& cfg);

  // ---- geometry and sizes
  const Config& config() const { return cfg_; }
  std::size_t particleCount() const { return n_particles_; }
  std::size_t siteCount() const { return sites_; }
  int stencilSize() const { return static_cast<int>(off_.size()); }
  double horizon() const { return delta_; }
  double particleVolume() const { return volume_; }
  double micromodulus() const { return law_.micromodulus; }
  std::size_t bytesAllocated() const;
  double bondsPerParticle() const;  // intact directed bonds per particle (now)
  // Reference position of a site.
  std::array<double, 3> position(std::size_t g) const;
  // Sites of the particles in spatial order (x fastest).
  const std::vector<std::uint32_t>& particleSites() const { return particle_sites_; }
  const std::vector<std::uint32_t>& embeddedSites() const { return embedded_sites_; }
  // Site g holds an embedded (coupling) point: moved by the coupled module, not integrated.
  bool embedded(std::size_t g) const { return embedded_[g] != 0; }
  // Bond k of site g is intact (the bond graph: floes.cpp), and site g's neighbour k is g + offset.
  bool intact(std::size_t g, int k) const { return bondIntact(g, k); }
  std::int64_t stencilOffset(int k) const { return off_[static_cast<std::size_t>(k)]; }
  // Component d of site g is integrated (a real particle, not prescribed by a boundary box).
  bool integrated(std::size_t g, int d) const { return free_mask_[g] >> d & 1u; }
  // c beta_k V / |xi_k| of offset k: the bond force density is this x G s (xi+eta)/|xi+eta| (eq. 2).
  double bondCoefficient(int k) const { return bond_[static_cast<std::size_t>(k)].stiffness; }

  // ---- time stepping
  double stableTimeStep() const;  // eq. 14, minimum over particles
  void initialize(double dt);     // ADR fictitious density needs dt
  // Advance t_n -> t_{n+1}. adr_global: {num, den} summed over all modules after the previous
  // step, or nullptr to use this model's own sums of the previous step. want_energy: compute
  // the strain energy on this step (with Config::energy; the bond forces are bitwise the same
  // either way: pd_kernel.cpp).
  void step(std::uint64_t n, double dt, const double* adr_global = nullptr, bool want_energy = true);
  const StepSums& sums() const { return sums_; }
  const PhaseTimes& phaseTimes() const { return phase_; }
  // Extra forces (contact, gravity and buoyancy; modules/pd/src/contact.*): called every step
  // after the bond and body forces, before the integration; adds force densities [N/m^3] to f.
  std::function<void(std::array<std::vector<double>, 3>& f)> external_forces;
  // Damping coefficient used by the last ADR step.
  double adrDamping() const { return adr_c_; }
  // Kinetic energy of the integrated mass (as StepSums::kinetic_mass) + strain energy at the
  // current u and v [J], without touching the bonds (the guard's initial energy E0).
  double currentEnergy() const;
  // Work already done toward the coming interval [t_n, t_{n+1}] (the f^n half of the
  // trapezoid, StepSums::work) [J].
  double pendingWork() const { return pending_work_; }

  // ---- restart: every array and counter that changes after initialize() (bitwise). restore
  // needs a model built from the same scene and initialized with the same dt; a checkpoint of
  // another lattice is refused naming both.
  void saveState(floe::CheckpointWriter& w) const;
  void restoreState(const floe::CheckpointReader& r, const std::string& path);

  // ---- fields on sites (padded lattice)
  double* ux() { return u_[0].data(); }
  double* uy() { return u_[1].data(); }
  double* uz() { return u_[2].data(); }
  const std::array<std::vector<double>, 3>& displacement() const { return u_; }
  const std::array<std::vector<double>, 3>& velocity() const { return v_; }
  std::array<std::vector<double>, 3>& velocity() { return v_; }
  const std::array<std::vector<double>, 3>& forceDensity() const { return f_; }
  // Embedded points: displacement in (3 per point, in embeddedSites() order), bond force out [N].
  void setEmbeddedDisplacement(const double* values);
  void embeddedForce(double* values) const;

  // ---- diagnostics and outputs (not in the time loop)
  double damage(std::size_t g) const;                // eq. 5, partial-volume weighted
  std::vector<double> damageField() const;           // per particle, particleSites() order
  std::int64_t intactBonds() const;                  // directed
  std::int64_t brokenBonds() const { return (initial_intact_ - intactBonds()) / 2; }
  double strainEnergy();                             // recomputes forces at the current u [J]
  double kineticEnergy() const;                      // at the last integer step [J]
  double strainEnergyDensity(std::size_t g) const;   // W_i [J/m^3] at the current u
  // Total force [N] of the bonds crossing the plane x_axis = coordinate (on the low side).
  double sectionForce(int axis, double coordinate) const;
  const std::array<std::vector<double>, 3>& correction() const { return gcorr_; }
  // The sheet's bending stiffness and flexural strength, from a pure cylindrical bending field
  // imposed on the bonds of one interior particle column (the model is not changed). Throws
  // where the model is not a 3D sheet or has no column a horizon away from every in-plane edge.
  SheetBending sheetBending() const;
  // s0 (and the compressive limit k s0) after build: `flexural_strength` (pd_module.cpp).
  void setCriticalStretch(double s0);
  // ---- crushing at the contact (`contact.crushing_failure: contact`, contact.hpp)
  // The bonds of these sites (both ends' tests) do not fail in the following steps, until the
  // next call: the particles in contact with the hull, whose only failure is the crushing. Empty: none.
  void setUnbreakable(const std::vector<std::uint32_t>& sites);
  // Breaks every intact bond of each site (the particles the hull has overrun while crushing
  // them). Returns the directed bonds broken; they count in this step's sums().broken.
  std::int64_t crushParticles(const std::vector<std::uint32_t>& sites);
  // Computes f at the current u without integrating (for tests / diagnostics).
  void computeForces(bool energy);

 private:
  template <bool k3D, bool kEnergy, bool kCorrection, class R>
  void forceKernel();
  void integrate(std::uint64_t n, double dt, const double* adr_global);
  // The phases of build(), in order (pd_model.cpp).
  void buildLattice(const Config& cfg);
  void buildStencil(const Config& cfg);
  void buildParticles(const Config& cfg);
  void buildBonds(const Config& cfg);
  void buildSurfaceCorrection(const Config& cfg);
  void initializeState(const Config& cfg);
  bool crossesPrecrack(const std::array<double, 3>& a, const std::array<double, 3>& b) const;
  double bondStiffnessSum(std::size_t g) const;
  bool bondIntact(std::size_t g, int k) const {
    return bits_[static_cast<std::size_t>(k >> 6) * sites_ + g] >> (k & 63) & 1;
  }
  // bond_ from law_ and the stencil (build, setCriticalStretch).
  void setBondConstants();
  // Surface-correction factor G of bond k of site g (1 without correction).
  double bondFactor(std::size_t g, int k) const;
  // Deformed bond k of site g at the current u (the kernel's arithmetic, outside the time loop).
  struct BondGeometry {
    double p[3];  // xi + eta
    double num;   // |xi + eta|^2 - |xi|^2 = eta . (2 xi + eta)
    double r;     // |xi + eta|
    double L;     // |xi|
    double G;     // correction factor
    double stretch() const { return num / (L * (r + L)); }  // eq. 3 without cancellation
  };
  BondGeometry bondGeometry(std::size_t g, int k) const;
  BondGeometry bondGeometry(std::size_t g, int k, const double e[3]) const;  // eta = e (not u)
  std::vector<std::int64_t> latticeDescriptor() const;
  void matchMoments();  // sum_k c G beta V / |xi| over intact bonds

  Config cfg_;
  int dim_ = 3;
  double dx_ = 0, delta_ = 0, volume_ = 0;
  BondLaw law_;  // the bond law (bond_law.hpp)
  int pad_ = 0;
  std::array<int, 3> n_{0, 0, 0};       // lattice sites per direction (unpadded)
  std::array<int, 3> np_{0, 0, 0};      // lattice extent (no padding: see slack_)
  std::array<int, 3> imin_{0, 0, 0};    // lattice index of the first site
  std::size_t slack_ = 0;               // sites before and after the lattice: max |offset|
  std::vector<std::array<int, 3>> step_;  // the stencil offsets in lattice indices
  std::array<long, 3> latticeIndex(std::size_t g) const;
  // Site g + off_[k] is a lattice site inside the lattice (not across its faces) that exists.
  bool neighbour(std::size_t g, int k) const;
  std::size_t sites_ = 0, n_particles_ = 0;
  int words_ = 0;

  // Stencil (per offset k): site offset, xi, |xi|, partial volume beta, 0.5 n_d^2 for the
  // surface-correction interpolation, and the bond law's constants of the offset.
  std::vector<std::int64_t> off_;
  std::vector<double> xi_[3], len_, beta_, half_n2_[3];
  std::vector<BondLaw::BondConstants<double>> bond_;

  struct Row { std::uint32_t start, length; };
  std::vector<Row> rows_;
  std::vector<std::uint8_t> exists_, embedded_;
  std::vector<std::uint32_t> particle_sites_, embedded_sites_;
  std::vector<std::uint64_t> bits_;  // words_ * sites_
  std::vector<std::uint64_t> row_active_;  // per row: offsets with any bond (words_ each)
  // Runs of consecutive stencil offsets with the same (xi_y, xi_z) (one neighbour row, x-offsets
  // only), within one mask word and at most kMaxGroup long: the kernel computes a run's bonds in
  // one pass over the row, with u_i, G_i, f_i and the mask word in registers (pd_kernel.cpp).
  struct OffsetGroup { int begin, end; };
  static constexpr int kMaxGroup = 8;
  std::vector<OffsetGroup> groups_;

  std::array<std::vector<double>, 3> u_, v_, f_, gcorr_;
  std::vector<double> beta_sum0_;  // per site: sum of beta over the reference family (damage)

  // Prescribed components (sparse): site, component mask, type, value.
  struct Prescribed { std::uint32_t site; std::uint8_t mask; BcType type; std::array<double, 3> value; };
  std::vector<Prescribed> prescribed_;
  std::vector<std::uint8_t> free_mask_;  // per site: bit d set = component d integrated
  struct BodyForce { std::uint32_t site; std::array<double, 3> value; };
  std::vector<BodyForce> body_;

  // ADR
  double dt_ = 0, adr_c_ = 0, adr_prev_num_ = 0, adr_prev_den_ = 0;
  bool adr_have_prev_ = false;
  std::vector<double> lambda_;                   // fictitious density per site
  std::array<std::vector<double>, 3> fprev_;     // F^{n-1} / lambda

  // Energy-balance work (StepSums::work): bond forces on the prescribed components before the
  // body and external forces are added; f after the body forces (external work = f - fb_ on
  // free components, rows only, allocated when external_forces is set); coupling work of the
  // embedded particles' last move.
  std::vector<double> prescribed_f_, prescribed_du_;  // f^n, u^{n+1} - u^n per prescribed entry
  std::array<std::vector<double>, 3> fb_;              // rows: f_ext of this step
  std::vector<double> emb_du_;                         // last move of the embedded particles
  double pending_work_ = 0, bc_work_a_ = 0, bc_work_b_ = 0;
  std::vector<double> row_w_;

  // Per-row partial sums (deterministic reductions).
  std::vector<double> row_e_, row_k_, row_num_, row_den_;
  std::vector<std::int64_t> row_broken_;
  StepSums sums_;
  PhaseTimes phase_;
  std::int64_t initial_intact_ = 0;
  bool first_step_ = true;

  // Crushing at the contact (setUnbreakable, crushParticles): per site 1 = its bonds do not
  // fail; per row 1 = a bond of the row has an unbreakable end (the kernel's checked path);
  // the sites and rows set; per site its row; per offset k the offset -k. Allocated on first use.
  std::vector<std::uint8_t> unbreakable_, row_unbreakable_;
  std::vector<std::uint32_t> unbreakable_sites_, unbreakable_rows_, site_row_;
  std::vector<int> opposite_;
};

}  // namespace floe::pd
