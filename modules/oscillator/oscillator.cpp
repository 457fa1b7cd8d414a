#include "oscillator.hpp"

#include "floe/checkpoint.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace floe::oscillator {

void chainForces(const Chain& c, const std::vector<double>& u, std::vector<double>& f) {
  const int n = c.masses;
  for (int i = 0; i < n; ++i) f[i] = 0.0;
  for (int i = 0; i + 1 < n; ++i) {
    double s = c.stiffness * (u[i + 1] - u[i]);  // tension of spring i
    f[i] += s;
    f[i + 1] -= s;
  }
  if (c.wall == "start") f[0] -= c.stiffness * u[0];
  if (c.wall == "end") f[n - 1] -= c.stiffness * u[n - 1];
}

Description Oscillator::describe() const {
  Description d;
  d.kind = "oscillator";
  d.summary = "mass-spring chain along x (the orchestrator's mock module)";
  d.meshes = {
      {"end", {{"displacement", 1, true, FieldTiming::State, false, "m"},
               {"force", 1, false, FieldTiming::State, true, "N"}}},
      {"partner", {{"displacement", 1, false, FieldTiming::State, false, "m"},
                   {"force", 1, true, FieldTiming::Response, true, "N"}}},
  };
  d.results = {"end_displacement_m", "total_energy_J"};
  return d;
}

void Oscillator::configure(const Params& p) {
  c_.masses = static_cast<int>(p.integer("masses", 1, 1000000));
  c_.mass = p.number("mass", Range::positive());
  c_.stiffness = p.number("stiffness", Range::positive());
  c_.origin = p.number("origin", 0.0);
  c_.spacing = p.number("spacing", 1.0, Range::positive());
  c_.wall = p.choice("wall", "none", {"none", "start", "end"});
  c_.couple = p.choice("couple", "none", {"none", "start", "end"});
  c_.coupling_stiffness = p.number("coupling_stiffness", 0.0, Range::nonNegative());
  if (c_.coupling_stiffness > 0 && c_.couple == "none")
    p.fail("coupling_stiffness", "needs `couple: start|end` to say which node the spring joins");
  c_.initial_displacement = p.numbers("initial_displacement", std::vector<double>(c_.masses, 0.0), c_.masses);
  c_.initial_velocity = p.numbers("initial_velocity", std::vector<double>(c_.masses, 0.0), c_.masses);
  c_.abort_at_step = p.integer("abort_at_step", -1, -1, 1000000000000LL);
  c_.hang_at_step = p.integer("hang_at_step", -1, -1, 1000000000000LL);
}

void Oscillator::setup() {
  u_ = c_.initial_displacement;
  v_ = c_.initial_velocity;
  f_.assign(c_.masses, 0.0);
}

double Oscillator::stableTimeStep() const {
  // Gershgorin bound of the largest eigenvalue of M^-1 K: 2 * (sum of springs at a node) / m.
  double k_node = 2 * c_.stiffness + c_.coupling_stiffness;
  double lambda = 2 * k_node / c_.mass;
  return 2.0 / std::sqrt(lambda);  // central difference: dt < 2 / omega_max
}

CouplingMesh Oscillator::couplingMesh(const std::string& mesh) {
  CouplingMesh m;
  double x = c_.origin + c_.coupleNode() * c_.spacing;
  if (mesh == "end" && c_.couple != "none") m.points = {x, 0, 0};
  if (mesh == "partner" && c_.coupling_stiffness > 0) m.points = {x, 0, 0};
  return m;
}

void Oscillator::initialize(double dt) {
  dt_ = dt;
  // v^{-1/2} is formed at the first step from a^0, which needs the coupling inputs of step 0.
}

void Oscillator::readData(const std::string& mesh, const std::string& field, std::span<const double> v) {
  if (v.empty()) return;
  if (mesh == "end" && field == "force") coupling_force_in_ = v[0];
  else if (mesh == "partner" && field == "displacement") partner_displacement_ = v[0];
  else throw std::runtime_error("oscillator reads no " + mesh + "." + field);
}

void Oscillator::advance(const StepInfo& step) {
  if (static_cast<long long>(step.step) == c_.abort_at_step) std::abort();
  if (static_cast<long long>(step.step) == c_.hang_at_step)
    for (;;) pause();
  chainForces(c_, u_, f_);
  const int k = c_.coupleNode();
  if (c_.coupling_stiffness > 0) {
    double s = c_.coupling_stiffness * (partner_displacement_ - u_[k]);  // coupling spring tension
    f_[k] += s;
    coupling_force_out_ = -s;
  }
  if (c_.couple != "none") f_[k] += coupling_force_in_;
  for (int i = 0; i < c_.masses; ++i) {
    double a = f_[i] / c_.mass;
    if (step.step == 0) v_[i] -= 0.5 * dt_ * a;  // v^{-1/2}
    v_[i] += dt_ * a;
    u_[i] += dt_ * v_[i];
  }
}

void Oscillator::writeData(const std::string& mesh, const std::string& field, std::span<double> v) {
  if (v.empty()) return;
  if (mesh == "end" && field == "displacement") v[0] = u_[c_.coupleNode()];
  else if (mesh == "partner" && field == "force") v[0] = coupling_force_out_;
}

double Oscillator::energy() const {
  double e = 0;
  for (int i = 0; i < c_.masses; ++i) e += 0.5 * c_.mass * v_[i] * v_[i];
  for (int i = 0; i + 1 < c_.masses; ++i) e += 0.5 * c_.stiffness * (u_[i + 1] - u_[i]) * (u_[i + 1] - u_[i]);
  return e;
}

void Oscillator::scalars(Scalars& out) const {
  for (int i = 0; i < c_.masses && i < 64; ++i) {
    std::string name = "u";  // (not "u" + std::to_string(i): a GCC 12 -Wrestrict false positive)
    name += std::to_string(i);
    out.set(name, u_[i]);
  }
  out.set("energy_J", energy());
}

void Oscillator::writeOutput(const OutputRequest& r) {
  if (!writer_.isOpen() && writer_.open(r.dir, r.name) == FieldSeriesWriter::Opened::Fresh) {
    std::vector<double> pts;
    for (int i = 0; i < c_.masses; ++i) {
      pts.push_back(c_.origin + i * c_.spacing);
      pts.push_back(0);
      pts.push_back(0);
    }
    writer_.setMesh(pts, Topology::Polyvertex);
  }
  std::vector<double> disp(3 * c_.masses, 0.0);
  for (int i = 0; i < c_.masses; ++i) disp[3 * i] = u_[i];
  writer_.beginStep(r.time);
  writer_.pointField("displacement", disp, 3);
  writer_.pointField("velocity_x", v_, 1);
  writer_.endStep();
  if (r.last) writer_.close();
}

void Oscillator::saveCheckpoint(const std::string& path) const {
  CheckpointWriter w(path, "floe-oscillator");
  w.put("u", u_);
  w.put("v", v_);
  w.put("dt", dt_);
  w.scalar("coupling_force_in_N", coupling_force_in_);
  w.scalar("partner_displacement_m", partner_displacement_);
  w.scalar("coupling_force_out_N", coupling_force_out_);
  w.putText("fields", writer_.snapshot());
  w.commit();
}

void Oscillator::restoreCheckpoint(const std::string& path) {
  CheckpointReader r(path, "floe-oscillator");
  r.get("u", u_);
  r.get("v", v_);
  dt_ = r.scalar("dt");
  // The layout of the positional array written before issue 14.
  const CheckpointLegacy coupling(r, "coupling", {"coupling_force_in_N", "partner_displacement_m", "coupling_force_out_N"});
  coupling_force_in_ = coupling.scalar("coupling_force_in_N");
  partner_displacement_ = coupling.scalar("partner_displacement_m");
  coupling_force_out_ = coupling.scalar("coupling_force_out_N");
  writer_.restore(r.text("fields"));  // resumed at the next writeOutput
}

std::map<std::string, double> Oscillator::finalize() {
  return {{"end_displacement_m", u_[c_.masses - 1]}, {"total_energy_J", energy()}};
}

}  // namespace floe::oscillator
