#include "floe/fem/module_base.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace floe::fem {

floe::Description femDescription(const std::string& kind, const std::string& summary) {
  floe::Description d;
  d.kind = kind;
  d.summary = summary;
  floe::MeshDecl m;
  m.name = "interface";
  m.fields.push_back({"displacement", 3, true, floe::FieldTiming::State, false, "m"});
  m.fields.push_back({"force", 3, false, floe::FieldTiming::State, true, "N"});
  d.meshes.push_back(m);
  d.results = {"tip_deflection_m", "tip_deflection_mean_m", "reaction_force_N"};
  return d;
}

double relativeResidual(const std::vector<double>& lhs, const std::vector<double>& rhs,
                        const std::vector<std::uint8_t>& constrained) {
  double r2 = 0, f2 = 0, k2 = 0;
  for (std::size_t i = 0; i < lhs.size(); ++i) {
    k2 += lhs[i] * lhs[i];
    if (constrained[i]) continue;
    const double r = rhs[i] - lhs[i];
    r2 += r * r;
    f2 += rhs[i] * rhs[i];
  }
  const double ref = std::sqrt(std::max(f2, k2));
  return ref > 0 ? std::sqrt(r2) / ref : 0.0;
}

void externalPower(const std::vector<double>& fint, const std::vector<double>& fext,
                   const std::vector<std::uint8_t>& constrained, std::vector<double>& P) {
  P.resize(fint.size());
  for (std::size_t i = 0; i < fint.size(); ++i) P[i] = constrained[i] ? fint[i] : fext[i];
}

void femScalars(floe::Scalars& out, double kinetic, double strain, double work, double residual, bool has_probe,
                double tip) {
  out.set("kinetic_energy", kinetic);
  out.set("strain_energy", strain);
  out.set("external_work", work);
  out.set("total_energy", kinetic + strain - work);
  out.set("relative_residual", residual);
  if (has_probe) out.set("tip_deflection", tip);
}

void checkDisplacementBound(const std::string& kind, const std::vector<double>& u, const Mesh& mesh,
                            const floe::StepInfo& step, const std::function<std::array<double, 3>(std::size_t)>& where,
                            const std::function<int(std::size_t)>& axis) {
  double span = 0;
  for (int a = 0; a < 3; ++a) span += (mesh.hi[a] - mesh.lo[a]) * (mesh.hi[a] - mesh.lo[a]);
  const double bound = 10 * std::sqrt(span);
  for (std::size_t i = 0; i < u.size(); ++i) {
    if (!(std::abs(u[i]) > bound)) continue;
    const auto x = where(i);
    const std::string buf = fmt::format(
        "{}: displacement {:g} m at step {} (t = {:.6g} s), dof {} (u{}) at ({:.6g}, {:.6g}, {:.6g}) m, is more than "
        "10 x the body's size {:.4g} m: the run went unstable (an implicit FEM coupled explicitly with PD? "
        "floe-fem-dealii: solver: central)",
        kind.c_str(), u[i], static_cast<unsigned long long>(step.step), step.time, i, char('x' + axis(i)), x[0], x[1],
        x[2], bound / 10);
    throw std::runtime_error(buf);
  }
}

void checkCheckpointDt(const std::string& kind, const std::string& path, double saved_dt, double dt) {
  if (saved_dt == dt) return;
  const std::string buf = fmt::format("{}: checkpoint {} was written with dt = {:.17g} s; this run has dt = {:.17g} s",
                                      kind.c_str(), path.c_str(), saved_dt, dt);
  throw std::runtime_error(buf);
}

floe::Description FemModuleBase::describe() const { return femDescription(kind(), summaryLine()); }

void FemModuleBase::configure(const floe::Params& params) {
  model_.configure(params);
  guard_.read(params);
  params.finish();
}

// Stability guards, after every step: the kinetic and strain energies are sums over every dof
// computed anyway, so a NaN or Inf anywhere shows in them; only then are the nodes scanned.
//
// Energy balance (every guard.window steps, default 1): E = E_kin + E_elastic (Winkler springs included)
// of a stable system is at most E0 + W_ext, W_ext the work of every non-internal force (loads,
// gravity, coupling forces read from readData, support reactions on prescribed dofs); damping
// only removes energy. The run stops when
//   E > guard.energy_growth * (E0 + max(W_ext, 0)) + floor,
//   floor = dt^2/2 sum_free |f_ext + f_cp|_i^2 / m_i + 1e-9 (E0 + sum_n |dW_n|):
// the kinetic energy one step of the present forces can give before their work is counted
// (central difference reports v^n, which already holds dt/2 of the step's impulse), and the
// round-off of the work sum. A loading from rest therefore never trips it (E ~ W_ext); an
// unstable dt grows E exponentially while W_ext of bounded loads grows at most linearly in u.
// The reported energies of central difference exceed the conserved discrete energy by at
// most 1 / (1 - (omega dt / 2)^2) in each mode (5.3 at 0.9 x the exact limit, energy all in
// the highest mode): the default growth 10 leaves room for it.
void FemModuleBase::beginEnergyMonitor(double dt) {
  dt_init_ = dt;
  model_.internalForce(u_.data(), fint_.data());
  double e = 0;
  for (std::size_t i = 0; i < model_.ndof; ++i) e += 0.5 * model_.mass[i] * v_[i] * v_[i] + 0.5 * u_[i] * fint_[i];
  guard_.start(e);
}

void FemModuleBase::checkGuards(const floe::StepInfo& step) {
  const double e = kinetic_ + strain_;
  const int dim = model_.dim;
  std::string buf;
  if (!std::isfinite(e) || !std::isfinite(guard_.work())) {
    for (std::size_t i = 0; i < model_.ndof; ++i) {
      if (std::isfinite(u_[i]) && std::isfinite(v_[i])) continue;
      const std::size_t n = i / dim;
      const double* x = &model_.mesh.x[3 * n];
      buf = fmt::format(
          "{}: non-finite state at step {} (t = {:.6g} s): node {} at ({:.6g}, {:.6g}, {:.6g}) m has u{} = {:g}, "
          "v{} = {:g}; dt {:.6g} s vs stable dt {:.6g} s: dt above the stable limit, or coupling forces too stiff?",
          kind().c_str(), static_cast<unsigned long long>(step.step), step.time, n, x[0], x[1], x[2],
          char('x' + i % dim), u_[i], char('x' + i % dim), v_[i], step.dt, stableTimeStep());
      throw std::runtime_error(buf);
    }
    for (std::size_t i = 0; i < model_.ndof; ++i)
      if (!std::isfinite(fcp_[i])) {
        buf = fmt::format("{}: non-finite coupling force at step {} on node {}", kind().c_str(),
                          static_cast<unsigned long long>(step.step), i / model_.dim);
        throw std::runtime_error(buf);
      }
    // The state is finite but its energy overflows: name the fastest node.
    std::size_t worst = 0;
    for (std::size_t i = 0; i < model_.ndof; ++i)
      if (std::abs(v_[i]) > std::abs(v_[worst])) worst = i;
    const double* x = &model_.mesh.x[3 * (worst / dim)];
    buf = fmt::format(
        "{}: non-finite energy at step {} (kinetic {:g} J, strain {:g} J, work {:g} J); fastest node {} at "
        "({:.6g}, {:.6g}, {:.6g}) m, v{} = {:g}; dt above the stable limit, or loads too large?",
        kind().c_str(), static_cast<unsigned long long>(step.step), kinetic_, strain_, guard_.work(), worst / dim, x[0],
        x[1], x[2], char('x' + worst % dim), v_[worst]);
    throw std::runtime_error(buf);
  }
  checkDisplacementBound(
      kind(), u_, model_.mesh, step,
      [&](std::size_t i) {
        const double* x = &model_.mesh.x[3 * (i / dim)];
        return std::array<double, 3>{x[0], x[1], x[2]};
      },
      [&](std::size_t i) { return static_cast<int>(i % dim); });
  if (!guard_.due(step.step)) return;
  if (!(e > guard_.bound(guard_.work(), 0.0))) return;  // the common case: no floor needed
  double impulse = 0;
  for (std::size_t i = 0; i < model_.ndof; ++i)
    if (!model_.constrained[i]) impulse += fext_[i] * fext_[i] / model_.mass[i];
  const double floor = 0.5 * step.dt * step.dt * impulse + 1e-9 * (guard_.e0() + guard_.workAbs());
  const double bound = guard_.bound(guard_.work(), floor);
  if (!(e > bound)) return;
  // Name the node holding the most kinetic energy (the largest displacement when at rest).
  std::size_t worst = 0;
  double worst_e = -1;
  for (std::size_t i = 0; i < model_.ndof; ++i) {
    const double ei = kinetic_ > 0 ? model_.mass[i] * v_[i] * v_[i] : std::abs(u_[i]);
    if (ei > worst_e) { worst_e = ei; worst = i; }
  }
  const double* x = &model_.mesh.x[3 * (worst / dim)];
  buf = fmt::format(
      "{}: energy balance violated at step {} (t = {:.6g} s): kinetic + strain energy {:.4g} J exceeds "
      "guard.energy_growth = {:g} x (initial energy {:.4g} J + work of loads and coupling forces {:.4g} J) + "
      "{:.3g} J; node {} at ({:.6g}, {:.6g}, {:.6g}) m has u{} = {:g}, v{} = {:g}; dt {:.6g} s vs stable dt {:.6g} s: "
      "dt above the stable limit, or coupling forces too stiff?",
      kind().c_str(), static_cast<unsigned long long>(step.step), step.time, e, guard_.energyGrowth(), guard_.e0(),
      std::max(guard_.work(), 0.0), floor, worst / dim, x[0], x[1], x[2], char('x' + worst % dim), u_[worst],
      char('x' + worst % dim), v_[worst], step.dt, stableTimeStep());
  throw std::runtime_error(buf);
}

void FemModuleBase::setup() {
  model_.build();
  const std::size_t n = model_.ndof;
  u_.assign(n, 0.0);
  v_.assign(n, 0.0);
  fcp_.assign(n, 0.0);
  fint_.assign(n, 0.0);
  fext_.assign(n, 0.0);
  if (model_.initial_static) solveStatic(model_, 0.0, true, nullptr, u_);
  model_.internalForce(u_.data(), fint_.data());
  strain_ = 0;
  for (std::size_t i = 0; i < n; ++i) strain_ += 0.5 * u_[i] * fint_[i];
  kinetic_ = 0;  // the guard's E0 and work: beginEnergyMonitor, at initialize
  residual_ = 1;
  time_ = 0;
}

floe::CouplingMesh FemModuleBase::couplingMesh(const std::string& mesh) {
  if (mesh != "interface") throw std::runtime_error(kind() + ": no mesh '" + mesh + "' (it has: interface)");
  floe::CouplingMesh cm;
  cm.cell_type = cells::name(cellType(model_.type));
  cm.points.reserve(model_.interface_nodes.size() * 3);
  for (std::int64_t n : model_.interface_nodes)
    for (int a = 0; a < 3; ++a) cm.points.push_back(model_.mesh.x[3 * n + a]);
  cm.cells = model_.interface_cells;
  return cm;
}

void FemModuleBase::readData(const std::string& mesh, const std::string& field, std::span<const double> values) {
  if (mesh != "interface" || field != "force")
    throw std::runtime_error(kind() + ": reads only interface.force, not " + mesh + "." + field);
  const auto& nodes = model_.interface_nodes;
  if (values.size() != nodes.size() * 3)
    throw std::runtime_error(kind() + ": interface.force: expected " + std::to_string(nodes.size() * 3) +
                             " values, got " + std::to_string(values.size()));
  const int dim = model_.dim;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i])) {
      const double* x = &model_.mesh.x[3 * nodes[i / 3]];
      const std::string buf = fmt::format(
          "{}: input interface.force is not finite ({:g}) at interface point {} (node {} at ({:.6g}, {:.6g}, {:.6g}) "
          "m)",
          kind().c_str(), values[i], i / 3, static_cast<long long>(nodes[i / 3]), x[0], x[1], x[2]);
      throw std::runtime_error(buf);
    }
  for (std::size_t i = 0; i < nodes.size(); ++i)
    for (int c = 0; c < dim; ++c) fcp_[nodes[i] * dim + c] = values[3 * i + c];
}

void FemModuleBase::writeData(const std::string& mesh, const std::string& field, std::span<double> values) {
  if (mesh != "interface" || field != "displacement")
    throw std::runtime_error(kind() + ": writes only interface.displacement, not " + mesh + "." + field);
  const auto& nodes = model_.interface_nodes;
  if (values.size() != nodes.size() * 3)
    throw std::runtime_error(kind() + ": interface.displacement: expected " + std::to_string(nodes.size() * 3) +
                             " values, got " + std::to_string(values.size()));
  const int dim = model_.dim;
  for (std::size_t i = 0; i < nodes.size(); ++i)
    for (int c = 0; c < 3; ++c) values[3 * i + c] = c < dim ? u_[nodes[i] * dim + c] : 0.0;
}

double FemModuleBase::relativeResidualOf(const std::vector<double>& fint, const std::vector<double>& fext) const {
  return floe::fem::relativeResidual(fint, fext, model_.constrained);
}

void FemModuleBase::externalPower(const std::vector<double>& fint, const std::vector<double>& fext,
                                  std::vector<double>& P) const {
  floe::fem::externalPower(fint, fext, model_.constrained, P);
}

void FemModuleBase::scalars(floe::Scalars& out) const {
  femScalars(out, kinetic_, strain_, guard_.work(), residual_, model_.has_probe, scalarTip());
  extraScalars(out);
}

void FemModuleBase::writeOutput(const floe::OutputRequest& request) {
  if (!writer_.isOpen() && writer_.open(request.dir, request.name) == floe::FieldSeriesWriter::Opened::Fresh) {
    writer_.setMesh(model_.mesh.x, fieldTopology(model_.type), model_.mesh.conn);
  }
  const std::size_t nn = model_.mesh.nodeCount();
  const int dim = model_.dim;
  std::vector<double> d(nn * 3, 0.0), v(nn * 3, 0.0);
  for (std::size_t n = 0; n < nn; ++n)
    for (int c = 0; c < dim; ++c) {
      d[3 * n + c] = u_[n * dim + c];
      v[3 * n + c] = v_[n * dim + c];
    }
  writer_.beginStep(request.time);
  writer_.pointField("displacement", d, 3);
  writer_.pointField("velocity", v, 3);
  writer_.endStep();
  if (request.last) writer_.close();
}

std::map<std::string, double> FemModuleBase::finalize() {
  std::map<std::string, double> r;
  if (writer_.isOpen()) writer_.close();
  if (!model_.has_probe) return r;
  model_.internalForce(u_.data(), fint_.data());
  model_.externalForce(time_, fext_.data());
  for (std::size_t i = 0; i < model_.ndof; ++i) fext_[i] += fcp_[i];
  r["tip_deflection_m"] = model_.probeCentre(u_.data());
  r["tip_deflection_mean_m"] = model_.probeMean(u_.data());
  r["reaction_force_N"] = model_.supportForce(fint_.data(), fext_.data());
  return r;
}

namespace {

std::string checkpointKind(std::string kind) {
  for (char& c : kind)
    if (c == '_') c = '-';
  return "floe-" + kind;  // "floe-fem", "floe-fem-implicit"
}

}  // namespace

// Everything that changes after initialize(): the state (u, v), the coupling force last read
// (it stays in effect until the next readData, and finalize() uses it), energies and work,
// residual, time, the guard's reference values, the field writer; then the integrator's own.
void FemModuleBase::saveCheckpoint(const std::string& path) const {
  floe::CheckpointWriter w(path, checkpointKind(kind()));
  w.integer("mesh_dim", model_.dim);
  w.integer("mesh_nodes", static_cast<std::int64_t>(model_.mesh.nodeCount()));
  w.integer("mesh_elements", static_cast<std::int64_t>(model_.mesh.elementCount()));
  w.integer("mesh_dofs", static_cast<std::int64_t>(model_.ndof));
  w.integer("mesh_interface_nodes", static_cast<std::int64_t>(model_.interface_nodes.size()));
  w.put("dt", dt_init_);
  w.put("u", u_);
  w.put("v", v_);
  w.put("fcp", fcp_);
  w.scalar("kinetic_energy_J", kinetic_);
  w.scalar("strain_energy_J", strain_);
  w.scalar("external_work_J", guard_.work());
  w.scalar("relative_residual", residual_);
  w.scalar("time_s", time_);
  w.scalar("initial_energy_J", guard_.e0());
  w.scalar("external_work_abs_J", guard_.workAbs());
  w.putText("fields", writer_.snapshot());
  saveState(w);
  w.commit();
}

void FemModuleBase::restoreCheckpoint(const std::string& path) {
  floe::CheckpointReader r(path, checkpointKind(kind()));
  // The layout of the positional array written before issue 14.
  static const char* const kMeshShape[5] = {"mesh_dim", "mesh_nodes", "mesh_elements", "mesh_dofs",
                                            "mesh_interface_nodes"};
  const floe::CheckpointLegacy mesh(r, "mesh_shape", {kMeshShape, kMeshShape + 5});
  if (!mesh.has("mesh_dim")) throw std::runtime_error(kind() + ": checkpoint " + path + " has no mesh shape");
  std::int64_t shape[5];
  for (int i = 0; i < 5; ++i) shape[i] = mesh.integer(kMeshShape[i]);
  const std::int64_t mine[5] = {model_.dim, static_cast<std::int64_t>(model_.mesh.nodeCount()),
                                static_cast<std::int64_t>(model_.mesh.elementCount()),
                                static_cast<std::int64_t>(model_.ndof),
                                static_cast<std::int64_t>(model_.interface_nodes.size())};
  if (!std::equal(shape, shape + 5, mine)) {
    const std::string buf = fmt::format(
        "{}: checkpoint {} was written for another mesh ({}D, {} nodes, {} elements, {} dofs, {} "
        "interface nodes); this scene's mesh has {}D, {} nodes, {} elements, {} dofs, {} interface "
        "nodes: restart with the scene the checkpoint was written with",
        kind().c_str(), path.c_str(), (long long)shape[0], (long long)shape[1], (long long)shape[2],
        (long long)shape[3], (long long)shape[4], (long long)mine[0], (long long)mine[1], (long long)mine[2],
        (long long)mine[3], (long long)mine[4]);
    throw std::runtime_error(buf);
  }
  checkCheckpointDt(kind(), path, r.scalar("dt"), dt_init_);
  r.get("u", u_);
  r.get("v", v_);
  r.get("fcp", fcp_);
  // The layout of the positional array written before issue 14 (its last value was unused).
  const floe::CheckpointLegacy energies(r, "energies",
                                        {"kinetic_energy_J", "strain_energy_J", "external_work_J", "relative_residual",
                                         "time_s", "initial_energy_J", "external_work_abs_J", "unused"});
  kinetic_ = energies.scalar("kinetic_energy_J");
  strain_ = energies.scalar("strain_energy_J");
  residual_ = energies.scalar("relative_residual");
  time_ = energies.scalar("time_s");
  guard_.restore(energies.scalar("initial_energy_J"), energies.scalar("external_work_J"),
                 energies.scalar("external_work_abs_J"));
  writer_.restore(r.text("fields"));  // resumed at the next writeOutput
  restoreState(r);
}

}  // namespace floe::fem
