#include "floe/energy_guard.hpp"

#include <limits>

namespace floe {

void EnergyGuard::read(const Params& module_params) {
  if (!module_params.has("guard")) return;
  const Params g = module_params.child("guard");
  energy_growth_ = g.number("energy_growth", energy_growth_, Range::closed(1.0, std::numeric_limits<double>::infinity()));
  window_ = static_cast<int>(g.integer("window", window_, 1, 1000000));
  g.finish();
}

}  // namespace floe
