// Short-range repulsive forces between PD particles (Silling & Askari 2005, "A meshfree method
// based on the peridynamic model of solid mechanics", section 6; the same law as EMU, LAMMPS'
// peri/pmb and Peridigm's short-range contact). Scene key `short_range` of the PD module.
//
// Bond-based PD has no interaction between particles whose bond has broken, or that were never
// bonded: crushed ice pushed by the hull passes through the intact ice behind it, broken-off
// pieces pass through the sheet and through each other. The short-range force is a contact
// spring between any two particles closer than
//     d_ij = min(reference_fraction |X_j - X_i|, distance_factor dx)
// (X the reference positions): the force density on particle i is
//     f_i = coefficient c (d_ij - |y_j - y_i|) / delta V_j (y_i - y_j) / |y_j - y_i|,
// c the micromodulus (eq. 10), delta the horizon, y the current positions. An intact bond never
// gets this close (0.9 |X_j - X_i| is a 10 % compression, far beyond the compressive limit), so in
// intact ice the force is zero; it acts only between crushed or broken-off material.
//
// Neighbours are found with a Verlet list over the current positions: every pair closer than
// d_ij + skin when the list was built, rebuilt when a particle has moved more than skin / 2 since,
// so no pair can come within d_ij unseen. The list of an undeformed lattice is empty (the closest
// reference pair, dx, sits 0.1 dx outside d_ij: skin < 0.1 dx). Each particle sums its own list in
// increasing neighbour order: results do not depend on the thread count or on when the list was
// rebuilt (a restart rebuilds it and continues bitwise).
#pragma once

#include <map>
#include <string>

#include "floe/module.hpp"
#include "floe/params.hpp"
#include "pd_model.hpp"  // Model; forward-declares floe::CheckpointWriter / CheckpointReader

namespace floe::pd {

struct ShortRangeOptions {
  bool on = false;                  // the scene has a `short_range` section
  double coefficient = 15.0;        // c_sr = coefficient * c (Silling & Askari: 15)
  double distance_factor = 1.35;    // d_ij <= distance_factor * dx (Silling & Askari: 1.35)
  double reference_fraction = 0.9;  // d_ij <= reference_fraction * |X_j - X_i| (0.9)
  double skin_factor = 0.05;        // Verlet skin = skin_factor * dx
  // Contacts one particle may have at once, for the stable time step (close packing: 12).
  int max_contacts = 12;
};

ShortRangeOptions parseShortRange(const floe::Params& p);

class ShortRange {
 public:
  ShortRangeOptions options;

  // After Model::build: the particles (embedded points excluded) and their reference positions.
  void setup(const Model& m);
  // Stiffness density sum that max_contacts short-range springs add to one particle
  // [N/m^4], the same measure as eq. 14's sum of c V_j / xi (0 when off).
  double stiffnessSum(const Model& m) const;
  // Adds the short-range force densities to f (Model::external_forces).
  void apply(const Model& m, std::array<std::vector<double>, 3>& f);
  void scalars(floe::Scalars& out) const;
  void results(std::map<std::string, double>& r) const;
  std::int64_t pairs() const { return pairs_; }  // pairs in contact in the last step (each once)
  std::int64_t maxContacts() const { return max_contacts_; }  // most contacts of one particle so far
  std::size_t listedPairs() const { return nbr_.size() / 2; }
  // Restart: the diagnostics; the list is rebuilt at the next step.
  void saveState(floe::CheckpointWriter& w) const;
  void restoreState(const floe::CheckpointReader& r);

 private:
  void rebuild(const Model& m);

  std::vector<std::uint32_t> sites_;              // lattice site of each particle
  std::array<std::vector<double>, 3> ref_;        // reference positions
  std::array<std::vector<double>, 3> u_build_;    // displacements when the list was built
  std::vector<std::uint32_t> active_;             // particles with a non-empty list
  std::vector<std::uint32_t> start_;              // CSR rows over particles
  std::vector<std::uint32_t> nbr_;                // neighbour particle (local index)
  std::vector<double> dist_;                      // d_ij of the entry
  std::vector<std::uint64_t> keys_;               // build scratch: sorted cell keys
  std::vector<std::uint32_t> order_;              // build scratch: particles by cell key
  double dx_ = 0, delta_ = 1, V_ = 0, c_ = 0, skin_ = 0, cell_ = 1;
  bool built_ = false;
  std::int64_t pairs_ = 0, max_pairs_ = 0, max_contacts_ = 0;
  double max_force_ = 0;  // largest pair force [N]
};

}  // namespace floe::pd
