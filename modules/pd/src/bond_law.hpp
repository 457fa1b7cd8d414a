// The bond law of the PD model: the prototype microelastic brittle (PMB) material (Silling 2000;
// the paper's eq. 2-4, 14-18). Everything the material decides lives here, as in a LAMMPS pair
// style: the micromodulus, the pairwise force, the bond energy, the bond stiffness, the critical
// stretch and the compressive limit. The lattice, the bond kinematics (eta, the stretch of eq. 3)
// and the loops stay in the model (pd_model.cpp, pd_kernel.cpp).
//
// The interface a bond law gives the model (a new law is a new struct with the same members, and
// BondLaw below names it; the model and the kernel use only that name):
//  - Pmb::constants(beta, V, |xi|): the law's constants for the bonds of one stencil offset
//    (as LAMMPS' init_one forms the coefficients of a type pair), in double; .as<R>() rounds them
//    to the precision R of the bond arithmetic (float with `precision: mixed`);
//  - BondConstants<R>::broken, ::forceScale, ::bondStiffness and Pmb::energyDensity: one bond, given the
//    kinematics num = |xi+eta|^2 - |xi|^2 = eta.(2 xi + eta), r = |xi+eta|, rl = r + |xi| and
//    the stretch s = num / (|xi| rl) (eq. 3 without cancellation), and the surface-correction
//    factor G of the bond (Madenci & Oterkus; 1 without correction).
// The kernel (pd_kernel.cpp) and the diagnostics (Model::strainEnergyDensity, sectionForce,
// bondStiffnessSum) call exactly these functions, so they compute the same numbers.
#pragma once

#include <limits>
#include <type_traits>

namespace floe::pd {

struct Pmb {
  double micromodulus = 0;  // c [N/m^6] (eq. 2)
  double critical_stretch = std::numeric_limits<double>::infinity();     // s0 (eq. 4); inf: no failure
  double compressive_stretch = std::numeric_limits<double>::infinity();  // |s_c| = k s0 (Section 5.1.1); inf: none

  // dimension 3: solid; 2: plane stress of thickness t. delta: the horizon [m]. The compressive
  // limit: compressive_strength sigma_c > 0: |s_c| = sigma_c / E; else compressive_factor k:
  // |s_c| = k s0 (the paper: 4); k = inf (or s0 = inf): no compressive failure.
  static Pmb make(int dimension, double youngs_modulus, double poissons_ratio, double thickness, double delta,
                  double critical_stretch, double compressive_factor, double compressive_strength = 0);

  // c = 18K/(pi delta^4), K = E/(3(1-2nu)) (3D; = 12E/(pi delta^4) of eq. 2 at nu = 1/4).
  static double micromodulus3D(double youngs_modulus, double poissons_ratio, double delta);
  // c = 9E/(pi t delta^3) (2D plane stress, Madenci & Oterkus).
  static double micromodulus2D(double youngs_modulus, double thickness, double delta);
  // s0 from the critical energy release rate G0: 3D eq. 15, 2D sqrt(4 pi G0/(9 E delta)).
  static double criticalStretchFromG0(int dimension, double G0, double youngs_modulus, double delta);
  // s0 from the fracture toughness K_IC: G0 = K_IC^2/E (eq. 17), then eq. 15 (3D: eq. 18).
  static double criticalStretchFromKIC(int dimension, double KIC, double youngs_modulus, double delta);

  // The law's constants for the bonds of one stencil offset xi (all in the precision R).
  template <class R>
  struct BondConstants {
    R stiffness;          // c beta V / |xi|: the bond's stiffness (eq. 14's sum) and force coefficient (eq. 2)
    R stiffness_xi2;      // c beta V |xi| (= stiffness |xi|^2): the energy coefficient
    R tension_limit;      // s0 |xi| (eq. 4)
    R compression_limit;  // |s_c| |xi|

    template <class T>
    BondConstants<T> as() const {
      return {static_cast<T>(stiffness), static_cast<T>(stiffness_xi2), static_cast<T>(tension_limit),
              static_cast<T>(compression_limit)};
    }
    // Eq. 4 with the compressive limit: s >= s0 or s <= -|s_c|, as num >= s0 |xi| rl (no division).
    [[gnu::always_inline]] bool broken(R num, R rl) const {
      return (num >= tension_limit * rl) | (num <= -compression_limit * rl);
    }
    // c G beta V s / |xi+eta| (eq. 2 times G beta V_j): the force density on i is this x (xi + eta).
    // Double: ((k G) num) / (r rl). Float: the bond arithmetic in R and G multiplied in double (a
    // narrowing conversion of G would be sunk into the kernel's `alive` branch, where GCC will
    // not if-convert it, and the loop would not vectorise).
    [[gnu::always_inline]] double forceScale(double G, R num, R r, R rl) const {
      if constexpr (std::is_same_v<R, double>) return stiffness * G * num / (r * rl);
      else return G * static_cast<double>(stiffness * num / (r * rl));
    }
    // c G beta V / |xi|: the bond's term of the stable-time-step sum (eq. 14) and of the ADR
    // fictitious density.
    [[gnu::always_inline]] double bondStiffness(double G) const { return static_cast<double>(stiffness) * G; }
  };

  // The bond's share of W_i [J/m^3 per V]: 1/2 (1/2 c s^2 |xi|) G beta V_j (Madenci & Oterkus);
  // W_i = V x the sum over the intact bonds of i. The constants by value: the kernel's energy
  // loop then keeps them in registers (as a member called on the kernel's constants it did not
  // vectorise; by value it compiles to the instructions of the hand-written kernel).
  template <class R>
  [[gnu::always_inline]] static double energyDensity(BondConstants<R> b, double G, double s) {
    return 0.25 * static_cast<double>(b.stiffness_xi2) * G * s * s;
  }

  // Constants of the bonds of length |xi| = length with partial volume beta, particle volume V.
  BondConstants<double> constants(double beta, double volume, double length) const {
    const double k = micromodulus * beta * volume / length;  // c beta V / |xi|
    return {k, k * length * length, critical_stretch * length, compressive_stretch * length};
  }
};

// The bond law of the PD model (pd_model.*, pd_kernel.cpp).
using BondLaw = Pmb;

}  // namespace floe::pd
