#include "dealii_fem.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>

#include "floe/cells.hpp"
#include "floe/checkpoint.hpp"
#include "floe/fem/module_base.hpp"

namespace floe::fem_dealii {

DealiiFem::DealiiFem() {
  model_.element_names = {"hex8", "Q1", "Q2", "quad4"};  // quad4: 2D plane stress, degree 1
  model_.solver_names = {"default", "static", "newmark", "central"};
}

floe::Description DealiiFem::describe() const {
  return floe::fem::femDescription(
      "fem_dealii", "reference FEM on deal.II 9.4: FE_Q degree 1 or 2 (hexahedra; quad4: plane-stress quadrilaterals, degree 1), GridGenerator mesh, UMFPACK static / Newmark / central");
}

void DealiiFem::configure(const floe::Params& params) {
  model_.configure(params);
  degree_ = model_.element_name == "Q2" ? 2 : 1;
  // The default for analysis: dynamic: Newmark alone, central difference where the scene couples
  // the module (an `interface`): Newmark coupled explicitly with PD diverges (docs/fem.md), so a
  // PD-FEM scene swaps this module in with `exec` alone.
  const bool coupled = params.has("interface");
  if (model_.solver == "default") {
    central_ = !model_.static_analysis && coupled;
    newmark_ = !model_.static_analysis && !coupled;
  } else {
    central_ = model_.solver == "central";
    newmark_ = model_.solver == "newmark";
  }
  if ((newmark_ || central_) && model_.static_analysis) params.fail("solver", model_.solver + " needs analysis: dynamic");
  if (model_.solver == "static" && !model_.static_analysis) params.fail("solver", "static needs analysis: static");
  if (model_.damping == "adr") {
    // Adaptive dynamic relaxation is floe-fem's way to a static answer; here it is a solve.
    if (!model_.static_analysis) params.fail("damping", "adr is for analysis: static");
  }
  alpha_ = model_.damping == "mass" ? model_.damping_alpha : 0.0;
  guard_.read(params);
  params.finish();
}

void DealiiFem::setup() {
  model_.buildMesh();
  solver_ = std::make_unique<DealiiSolver>(model_, degree_);
  buildInterface();
  const std::size_t n = solver_->dofCount();
  for (auto* v : {&u_, &v_, &a_, &fcp_, &fint_, &fext_, &rhs_, &unew_, &P_, &Pprev_, &Mv_}) v->assign(n, 0.0);
  if (model_.initial_static) solveStaticInitialState();
  solver_->stiffnessTimes(u_, fint_);
  strain_ = 0;
  for (std::size_t i = 0; i < n; ++i) strain_ += 0.5 * u_[i] * fint_[i];
  kinetic_ = 0;  // the guard's E0 and work: initialize
  residual_ = 1;
  time_ = 0;
  factored_ = false;
}

// Under all loads (those with `until` too), the prescribed dofs at their value at t = 0.
void DealiiFem::solveStaticInitialState() {
  solver_->factor(1.0, 0.0);
  std::vector<double> f(u_.size(), 0.0);
  solver_->externalForce(-std::numeric_limits<double>::infinity(), f);
  std::fill(u_.begin(), u_.end(), 0.0);
  solver_->solve(f, u_);
}

double DealiiFem::stableTimeStep() const {
  const double w = solver_ ? solver_->omegaMax() : 0.0;
  return w > 0 ? 2.0 / w : std::numeric_limits<double>::infinity();
}

// Q1: floe's interface nodes and their hex8 cells. Q2: the 27 support points of each of those
// cells (hex27, in floe/cells.hpp's order), found at the trilinear image of the reference
// points, so that the cell-interpolation to PD points uses the element's own shape functions and
// the forces read back reach every dof of the interface cells.
void DealiiFem::buildInterface() {
  namespace cells = floe::cells;
  interface_ = floe::CouplingMesh{};
  interface_dof_.clear();
  const auto& nodes = model_.interface_nodes;
  if (degree_ == 1) {
    interface_.cell_type = cells::name(floe::fem::cellType(model_.type));
    for (std::int64_t nd : nodes)
      for (int c = 0; c < 3; ++c) {
        interface_.points.push_back(model_.mesh.x[3 * nd + c]);
        interface_dof_.push_back(solver_->nodeDof(static_cast<std::size_t>(nd), c));
      }
    interface_.cells = model_.interface_cells;
    return;
  }
  const cells::Reference& q2 = cells::reference(cells::CellType::Hex27);
  interface_.cell_type = cells::name(cells::CellType::Hex27);
  std::map<std::size_t, std::int64_t> index;  // dof of component x -> interface point
  const std::size_t ncell = model_.interface_cells.size() / 8;
  for (std::size_t e = 0; e < ncell; ++e) {
    for (int a = 0; a < q2.nodes; ++a) {
      double N[cells::kMaxNodes], x[3] = {0, 0, 0};
      cells::shape(cells::CellType::Hex8, q2.xi[a].data(), N);
      for (int b = 0; b < 8; ++b) {
        const double* corner = &model_.mesh.x[3 * nodes[model_.interface_cells[8 * e + b]]];
        for (int c = 0; c < 3; ++c) x[c] += N[b] * corner[c];
      }
      long long dof[3];
      for (int c = 0; c < 3; ++c) dof[c] = solver_->dofAt(x, c);
      if (dof[0] < 0 || dof[1] < 0 || dof[2] < 0) {
        const std::string buf = fmt::format(
            "fem_dealii: no Q2 support point at ({:.9g}, {:.9g}, {:.9g}) m of interface cell {}", x[0], x[1], x[2], e);
        throw std::runtime_error(buf);
      }
      auto [it, fresh] = index.try_emplace(static_cast<std::size_t>(dof[0]), static_cast<std::int64_t>(index.size()));
      if (fresh)
        for (int c = 0; c < 3; ++c) {
          interface_.points.push_back(x[c]);
          interface_dof_.push_back(static_cast<std::size_t>(dof[c]));
        }
      interface_.cells.push_back(it->second);
    }
  }
}

floe::CouplingMesh DealiiFem::couplingMesh(const std::string& mesh) {
  if (mesh != "interface") throw std::runtime_error("fem_dealii: no mesh '" + mesh + "' (it has: interface)");
  return interface_;
}

void DealiiFem::initialize(double dt) {
  if (!(dt > 0)) throw std::runtime_error("fem_dealii: dt must be > 0");
  dt_ = dt;
  if (newmark_) solver_->factor(1.0, 4.0 / (dt * dt) + 2.0 * alpha_ / dt);
  else if (!central_) solver_->factor(1.0, 0.0);
  factored_ = true;
  const auto& con = solver_->constrained();
  const auto& vel = solver_->prescribedVelocity();
  for (std::size_t i = 0; i < v_.size(); ++i)
    if (con[i]) v_[i] = vel[i];
  solver_->stiffnessTimes(u_, fint_);
  solver_->externalForce(0.0, fext_);
  for (std::size_t i = 0; i < fext_.size(); ++i) fext_[i] += fcp_[i];
  started_ = false;
  if (newmark_) {
    // a0 from the equations of motion at t = 0: M a0 = f0 - K u0 - C v0 (consistent M).
    solver_->massTimes(v_, Mv_);
    for (std::size_t i = 0; i < rhs_.size(); ++i) rhs_[i] = fext_[i] - fint_[i] - alpha_ * Mv_[i];
    solver_->solveMass(rhs_, a_);
  }
  power(fint_, fext_, Pprev_);
  residual_ = residualOf(fint_, fext_);
  solver_->massTimes(v_, Mv_);
  double e = 0;
  for (std::size_t i = 0; i < u_.size(); ++i) e += 0.5 * v_[i] * Mv_[i] + 0.5 * u_[i] * fint_[i];
  guard_.start(e);
}

void DealiiFem::readData(const std::string& mesh, const std::string& field, std::span<const double> values) {
  if (mesh != "interface" || field != "force")
    throw std::runtime_error("fem_dealii: reads only interface.force, not " + mesh + "." + field);
  if (values.size() != interface_dof_.size())
    throw std::runtime_error("fem_dealii: interface.force: expected " + std::to_string(interface_dof_.size()) +
                             " values, got " + std::to_string(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i])) {
      const double* x = &interface_.points[3 * (i / 3)];
      const std::string buf = fmt::format(
          "fem_dealii: input interface.force is not finite ({:g}) at interface point {} ({:.6g}, {:.6g}, {:.6g}) m",
          values[i], i / 3, x[0], x[1], x[2]);
      throw std::runtime_error(buf);
    }
  for (std::size_t i = 0; i < values.size(); ++i) fcp_[interface_dof_[i]] = values[i];
}

void DealiiFem::writeData(const std::string& mesh, const std::string& field, std::span<double> values) {
  if (mesh != "interface" || field != "displacement")
    throw std::runtime_error("fem_dealii: writes only interface.displacement, not " + mesh + "." + field);
  if (values.size() != interface_dof_.size())
    throw std::runtime_error("fem_dealii: interface.displacement: expected " + std::to_string(interface_dof_.size()) +
                             " values, got " + std::to_string(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = u_[interface_dof_[i]];
}

// Central difference with the consistent mass (Newmark beta = 0, gamma = 1/2), in floe-fem's
// leapfrog form: the forces at t_n (K u^n, f_ext(t_n), the coupling force of step n),
// M a^n = f^n - K u^n (UMFPACK), v^{n+1/2} = ((1 - c dt/2) v^{n-1/2} + dt a^n) / (1 + c dt/2) with
// C = c M, u^{n+1} = u^n + dt v^{n+1/2}. The coupling force is used at the time it belongs to, as
// in floe-fem, which is what keeps the explicit PD-FEM coupling stable.
void DealiiFem::advanceCentral(const floe::StepInfo& step) {
  const std::size_t n = u_.size();
  const double dt = step.dt, t = step.time, t1 = t + dt;
  const auto& con = solver_->constrained();
  const auto& vel = solver_->prescribedVelocity();
  solver_->stiffnessTimes(u_, fint_);
  solver_->externalForce(t, fext_);
  for (std::size_t i = 0; i < n; ++i) {
    fext_[i] += fcp_[i];
    rhs_[i] = fext_[i] - fint_[i];
  }
  residual_ = residualOf(fint_, fext_);
  solver_->solveMass(rhs_, a_);
  // Energies at t_n (v^n ~ the mean of the half-step velocities, as floe-fem reports them).
  power(fint_, fext_, P_);
  solver_->massTimes(v_, Mv_);
  double ke = 0, se = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ke += 0.5 * v_[i] * Mv_[i];
    se += 0.5 * u_[i] * fint_[i];
  }
  const double c = alpha_, a = 1 - 0.5 * c * dt, b = 1 / (1 + 0.5 * c * dt);
  for (std::size_t i = 0; i < n; ++i) {
    if (con[i]) {
      v_[i] = vel[i];
      unew_[i] = vel[i] * t1;
      continue;
    }
    v_[i] = started_ ? (a * v_[i] + dt * a_[i]) * b : v_[i] + 0.5 * dt * (a_[i] - c * v_[i]);
    unew_[i] = u_[i] + dt * v_[i];
  }
  started_ = true;
  double dw = 0;
  for (std::size_t i = 0; i < n; ++i) dw += P_[i] * (unew_[i] - u_[i]);
  kinetic_ = ke;
  strain_ = se;
  guard_.addWork(dw);
  std::swap(u_, unew_);
  time_ = t1;
  checkGuards(step);
}

void DealiiFem::advance(const floe::StepInfo& step) {
  if (!factored_ || step.dt != dt_) initialize(step.dt);
  if (central_) return advanceCentral(step);
  const std::size_t n = u_.size();
  const double dt = step.dt, t1 = step.time + dt;
  const auto& con = solver_->constrained();
  const auto& vel = solver_->prescribedVelocity();
  solver_->externalForce(t1, fext_);
  for (std::size_t i = 0; i < n; ++i) {
    fext_[i] += fcp_[i];
    unew_[i] = con[i] ? vel[i] * t1 : 0.0;
  }
  if (!newmark_) {
    solver_->solve(fext_, unew_);
    for (std::size_t i = 0; i < n; ++i) v_[i] = con[i] ? vel[i] : 0.0;
  } else {
    const double c0 = 4.0 / (dt * dt), c1 = 4.0 / dt;
    for (std::size_t i = 0; i < n; ++i) P_[i] = c0 * u_[i] + c1 * v_[i] + a_[i] + alpha_ * (2.0 / dt * u_[i] + v_[i]);
    solver_->massTimes(P_, rhs_);
    for (std::size_t i = 0; i < n; ++i) rhs_[i] += fext_[i];
    solver_->solve(rhs_, unew_);
    for (std::size_t i = 0; i < n; ++i) {
      if (con[i]) {
        v_[i] = vel[i];
        a_[i] = 0;
        continue;
      }
      const double anew = c0 * (unew_[i] - u_[i]) - c1 * v_[i] - a_[i];
      v_[i] += 0.5 * dt * (a_[i] + anew);
      a_[i] = anew;
    }
  }
  // Energies (consistent mass), trapezoidal work and the residual at t_{n+1}.
  solver_->stiffnessTimes(unew_, fint_);
  power(fint_, fext_, P_);
  if (newmark_) solver_->massTimes(v_, Mv_);  // static: no kinetic energy
  double ke = 0, se = 0, dw = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (newmark_) ke += 0.5 * v_[i] * Mv_[i];
    se += 0.5 * unew_[i] * fint_[i];
    dw += 0.5 * (Pprev_[i] + P_[i]) * (unew_[i] - u_[i]);
  }
  kinetic_ = ke;
  strain_ = se;
  guard_.addWork(dw);
  std::swap(u_, unew_);
  std::swap(Pprev_, P_);
  if (!newmark_) {
    residual_ = residualOf(fint_, fext_);
  } else {
    // f - M a - C v against K u.
    solver_->massTimes(a_, P_);
    for (std::size_t i = 0; i < n; ++i) P_[i] = fext_[i] - P_[i] - alpha_ * Mv_[i];
    residual_ = residualOf(fint_, P_);
  }
  time_ = t1;
  checkGuards(step);
}

double DealiiFem::residualOf(const std::vector<double>& lhs, const std::vector<double>& rhs) const {
  return floe::fem::relativeResidual(lhs, rhs, solver_->constrained());
}

void DealiiFem::power(const std::vector<double>& fint, const std::vector<double>& fext, std::vector<double>& P) const {
  floe::fem::externalPower(fint, fext, solver_->constrained(), P);
}

// A non-finite state names its dof; a displacement beyond ten times the body's size stops the
// run (libs/fem); the energy balance E_kin + E_el <= growth (E0 + the largest W_ext so far), plus
// the round-off of the work sum and floe-fem's one-step floor, holds for a stable run.
void DealiiFem::checkGuards(const floe::StepInfo& step) {
  const double e = kinetic_ + strain_;
  std::string buf;
  if (!std::isfinite(e) || !std::isfinite(guard_.work())) {
    std::size_t bad = 0;
    while (bad + 1 < u_.size() && std::isfinite(u_[bad]) && std::isfinite(v_[bad])) ++bad;
    const auto x = solver_->dofPoint(bad);
    buf = fmt::format(
        "fem_dealii: non-finite state at step {} (t = {:.6g} s): dof {} (u{}) at ({:.6g}, {:.6g}, {:.6g}) m has u = "
        "{:g}, v = {:g}; "
        "loads or coupling forces not finite?",
        static_cast<unsigned long long>(step.step), step.time, bad, char('x' + solver_->component()[bad]), x[0], x[1],
        x[2], u_[bad], v_[bad]);
    throw std::runtime_error(buf);
  }
  floe::fem::checkDisplacementBound(
      "fem_dealii", u_, model_.mesh, step, [&](std::size_t i) { return solver_->dofPoint(i); },
      [&](std::size_t i) { return solver_->component()[i]; });
  // The largest work put in so far: the coupling force of an explicit partner takes energy out
  // again (W falls) while the PD side still holds it; an instability grows E exponentially anyway.
  if (!guard_.due(step.step)) return;
  double bound = guard_.bound(guard_.workMax(), 1e-9 * (guard_.e0() + guard_.workAbs()));
  if (!(e > bound && e > 0)) return;
  // floe-fem's floor: the kinetic energy one step of the present forces can give before their
  // work is counted, dt^2/2 sum_free f_i^2 / m_i (m_i: the consistent mass's row sum).
  std::vector<double> ones(u_.size(), 1.0), m;
  solver_->massTimes(ones, m);
  double impulse = 0;
  for (std::size_t i = 0; i < u_.size(); ++i)
    if (!solver_->constrained()[i] && m[i] > 0) impulse += fext_[i] * fext_[i] / m[i];
  bound += 0.5 * step.dt * step.dt * impulse;
  if (e > bound) {
    buf = fmt::format(
        "fem_dealii: energy balance violated at step {} (t = {:.6g} s): kinetic + strain energy {:.4g} J exceeds "
        "guard.energy_growth = {:g} x (initial energy {:.4g} J + largest work of loads and coupling forces {:.4g} J)",
        static_cast<unsigned long long>(step.step), step.time, e, guard_.energyGrowth(), guard_.e0(),
        std::max(guard_.workMax(), 0.0));
    throw std::runtime_error(buf);
  }
}

double DealiiFem::tipDeflection() const {
  if (!model_.has_probe || model_.probe_centre.empty() || !solver_) return 0.0;
  double s = 0;
  for (std::int64_t nd : model_.probe_centre)
    s += u_[solver_->nodeDof(static_cast<std::size_t>(nd), model_.probe_component)];
  return s / double(model_.probe_centre.size());
}

void DealiiFem::scalars(floe::Scalars& out) const {
  floe::fem::femScalars(out, kinetic_, strain_, guard_.work(), residual_, model_.has_probe, tipDeflection());
}

void DealiiFem::writeOutput(const floe::OutputRequest& request) {
  if (!writer_.isOpen() && writer_.open(request.dir, request.name) == floe::FieldSeriesWriter::Opened::Fresh)
    writer_.setMesh(model_.mesh.x, floe::fem::fieldTopology(model_.type), model_.mesh.conn);
  const std::size_t nn = model_.mesh.nodeCount();
  std::vector<double> d(nn * 3), v(nn * 3);
  for (std::size_t nd = 0; nd < nn; ++nd)
    for (int c = 0; c < 3; ++c) {
      d[3 * nd + c] = u_[solver_->nodeDof(nd, c)];
      v[3 * nd + c] = v_[solver_->nodeDof(nd, c)];
    }
  writer_.beginStep(request.time);
  writer_.pointField("displacement", d, 3);
  writer_.pointField("velocity", v, 3);
  writer_.endStep();
  if (request.last) writer_.close();
}

// The force the body exerts on its supports in the probe component: the sum over constrained
// dofs of (f_ext + f_cp - K u).
double DealiiFem::reactionForce() const {
  std::vector<double> fint, fext;
  solver_->stiffnessTimes(u_, fint);
  solver_->externalForce(time_, fext);
  const auto& con = solver_->constrained();
  const auto& comp = solver_->component();
  double s = 0;
  for (std::size_t i = 0; i < u_.size(); ++i)
    if (con[i] && comp[i] == model_.probe_component) s += fext[i] + fcp_[i] - fint[i];
  return s;
}

std::map<std::string, double> DealiiFem::finalize() {
  std::map<std::string, double> r;
  if (writer_.isOpen()) writer_.close();
  if (!model_.has_probe) return r;
  r["tip_deflection_m"] = tipDeflection();
  double mean = 0;
  if (!solver_->probeFaceMean(u_, mean)) {
    // A probe without a face: the mean over its nodes.
    const auto& nodes = model_.probe_nodes;
    for (std::int64_t nd : nodes) mean += u_[solver_->nodeDof(static_cast<std::size_t>(nd), model_.probe_component)];
    mean /= double(nodes.size());
  }
  r["tip_deflection_mean_m"] = mean;
  r["reaction_force_N"] = reactionForce();
  return r;
}

// The state after initialize(): u, v, a (Newmark's history), the coupling force last read,
// energies, work, residual, time, the trapezoid's last power and the field writer.
void DealiiFem::saveCheckpoint(const std::string& path) const {
  floe::CheckpointWriter w(path, "floe-fem-dealii");
  w.integer("degree", degree_);
  w.integer("dofs", static_cast<std::int64_t>(u_.size()));
  w.integer("mesh_nodes", static_cast<std::int64_t>(model_.mesh.nodeCount()));
  w.integer("mesh_interface_nodes", static_cast<std::int64_t>(interface_.pointCount()));
  w.put("dt", dt_);
  w.put("u", u_);
  w.put("v", v_);
  w.put("a", a_);
  w.put("fcp", fcp_);
  w.put("Pprev", Pprev_);
  w.flag("started", started_);
  w.scalar("kinetic_energy_J", kinetic_);
  w.scalar("strain_energy_J", strain_);
  w.scalar("external_work_J", guard_.work());
  w.scalar("external_work_abs_J", guard_.workAbs());
  w.scalar("external_work_max_J", guard_.workMax());
  w.scalar("initial_energy_J", guard_.e0());
  w.scalar("relative_residual", residual_);
  w.scalar("time_s", time_);
  w.putText("fields", writer_.snapshot());
  w.commit();
}

void DealiiFem::restoreCheckpoint(const std::string& path) {
  floe::CheckpointReader r(path, "floe-fem-dealii");
  const std::int64_t shape[4] = {r.integer("degree"), r.integer("dofs"), r.integer("mesh_nodes"),
                                 r.integer("mesh_interface_nodes")};
  const std::int64_t mine[4] = {degree_, static_cast<std::int64_t>(u_.size()),
                                static_cast<std::int64_t>(model_.mesh.nodeCount()),
                                static_cast<std::int64_t>(interface_.pointCount())};
  if (!std::equal(shape, shape + 4, mine)) {
    const std::string buf = fmt::format(
        "fem_dealii: checkpoint {} was written for another model (Q{}, {} dofs, {} nodes, {} interface "
        "nodes); this scene has Q{}, {} dofs, {} nodes, {} interface nodes",
        path.c_str(), (long long)shape[0], (long long)shape[1], (long long)shape[2], (long long)shape[3],
        (long long)mine[0], (long long)mine[1], (long long)mine[2], (long long)mine[3]);
    throw std::runtime_error(buf);
  }
  floe::fem::checkCheckpointDt("fem_dealii", path, r.scalar("dt"), dt_);
  r.get("u", u_);
  r.get("v", v_);
  r.get("a", a_);
  r.get("fcp", fcp_);
  r.get("Pprev", Pprev_);
  started_ = r.flag("started");
  kinetic_ = r.scalar("kinetic_energy_J");
  strain_ = r.scalar("strain_energy_J");
  guard_.restore(r.scalar("initial_energy_J"), r.scalar("external_work_J"), r.scalar("external_work_abs_J"),
                 r.scalar("external_work_max_J"));
  residual_ = r.scalar("relative_residual");
  time_ = r.scalar("time_s");
  writer_.restore(r.text("fields"));
}

}  // namespace floe::fem_dealii
