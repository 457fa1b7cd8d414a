// floe-bench pd: PD kernel throughput on a 3D block at delta = 3 dx (the paper's ice sheet
// lattice 280 x 160 x 4 by default), small random displacements so that no bond breaks.
// Same problem as ../shared/bench/lammps/in.pmb_ice (LAMMPS pair_style peri/pmb).
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "bench.hpp"
#include "bench_lattice.hpp"
#include "floe/json.hpp"
#include "pd_model.hpp"
#include "short_range.hpp"

namespace {

int runPd(int argc, char** argv) {
  int nx = 280, ny = 160, nz = 4, steps = 50, correction = 1, energy = 0, short_range = 0;
  std::string precision = "double";
  double amp = 5.0e-7;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) { std::fprintf(stderr, "floe-bench pd: %s needs a value\n", a.c_str()); std::exit(2); }
      return argv[++i];
    };
    if (a == "--nx") nx = std::atoi(next());
    else if (a == "--ny") ny = std::atoi(next());
    else if (a == "--nz") nz = std::atoi(next());
    else if (a == "--steps") steps = std::atoi(next());
    else if (a == "--correction") correction = std::atoi(next());
    else if (a == "--energy") energy = std::atoi(next());
    else if (a == "--short-range") short_range = std::atoi(next());
    else if (a == "--amp") amp = std::atof(next());
    else if (a == "--precision") precision = next();
    else if (a == "pd") continue;
    else {
      std::fprintf(stderr,
                   "usage: floe-bench pd [--nx N] [--ny N] [--nz N] [--steps N] [--correction 0|1] [--energy 0|1] "
                   "[--short-range 0|1] [--amp M] [--precision double|mixed]\n");
      return 2;
    }
  }
  floe::pd::Config c = floe::pd::benchLatticeConfig(nx, ny, nz);
  c.surface_correction = correction != 0;
  c.energy = energy != 0;
  if (precision != "double" && precision != "mixed") {
    std::fprintf(stderr, "floe-bench pd: --precision must be double or mixed, not %s\n", precision.c_str());
    return 2;
  }
  c.mixed_precision = precision == "mixed";
  floe::pd::Model m;
  m.build(c);
  floe::pd::benchDisplacements(m, amp);
  // --short-range 1: the short-range forces of the ship scenes (short_range.hpp), as LAMMPS'
  // peri/pmb always computes them; in this intact block their list stays empty.
  floe::pd::ShortRange sr;
  sr.options.on = short_range != 0;
  sr.setup(m);
  double short_range_s = 0;
  if (sr.options.on)
    m.external_forces = [&](std::array<std::vector<double>, 3>& f) {
      const auto t = std::chrono::steady_clock::now();
      sr.apply(m, f);
      short_range_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    };
  const double dt = 3.9e-5;
  m.initialize(dt);
  m.step(0, dt);  // warm-up
  const floe::pd::PhaseTimes before = m.phaseTimes();
  short_range_s = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 1; s <= steps; ++s) m.step(static_cast<std::uint64_t>(s), dt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double n = static_cast<double>(m.particleCount());
  const double bpp = m.bondsPerParticle();
  const double sps = wall / steps;
  // Per-step phase times (Model::step's timers): bond forces, integration (with body forces and
  // the energy-balance sums), external forces (here only the short-range forces). The guards
  // and the hull contact run in floe-pd, not in this kernel benchmark: a scene's summary.json
  // has them (guard_wall_s, contact_wall_s).
  const auto& pt = m.phaseTimes();
  const double force_s = (pt.force_s - before.force_s) / steps;
  const double update_s = (pt.update_s - before.update_s) / steps;
  const floe::json::Value o = {{"particles", m.particleCount()},
                               {"bonds_per_particle", bpp},
                               {"stencil", m.stencilSize()},
                               {"steps", steps},
                               {"threads", omp_get_max_threads()},
                               {"surface_correction", correction},
                               {"energy", energy},
                               {"precision", precision},
                               {"short_range", short_range},
                               {"short_range_pairs_listed", sr.listedPairs()},
                               {"s_per_step", sps},
                               {"particle_steps_per_s", n / sps},
                               {"bond_updates_per_s", n * bpp / sps},
                               {"bytes_per_particle", static_cast<double>(m.bytesAllocated()) / n},
                               {"broken_bonds", static_cast<long long>(m.brokenBonds())},
                               {"stable_dt", m.stableTimeStep()},
                               {"force_s", force_s},
                               {"update_s", update_s},
                               {"short_range_s", short_range_s / steps},
                               {"guard_s", nullptr},
                               {"contact_s", nullptr}};
  std::printf("%s\n", floe::json::text(o, 0).c_str());
  return 0;
}

}  // namespace

FLOE_BENCH("pd", "PD kernel throughput: --nx --ny --nz --steps [--correction 0|1] [--energy 0|1] [--short-range 0|1] [--precision double|mixed]",
           runPd);
