// The orchestrator's links to its modules: the ROUTER socket every module connects to, one
// Link per module, and the messaging over them (send, ask and await the replies while
// supervising the modules), from launch and handshake to teardown.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "curve_gate.hpp"
#include "floe/channel.hpp"
#include "floe/module.hpp"
#include "mapping.hpp"
#include "process.hpp"
#include "run_error.hpp"
#include "scene.hpp"

namespace floe::orch {

using Clock = std::chrono::steady_clock;

struct Exchange;  // plan.hpp

struct Link {
  ModuleSpec spec;
  std::string exe;
  Child child;
  bool connected = false;
  Description desc;
  double stable_dt = std::numeric_limits<double>::infinity();
  std::map<std::string, MeshData> meshes;  // by global name "inst/mesh"
  InMessage current, previous;              // the last two step replies
  bool stepped = false;                     // replied in the step under way
  std::vector<Exchange*> inputs;
  int level = 0;
  std::vector<std::string> scalar_names;
  std::string scalar_text;
  std::vector<OutBlock> out_blocks;
  std::string scratch;
  Clock::time_point asked;
  std::uint16_t expect = 0;
  // --record: the mesh calls made before INITIALIZE ("get M" / "set M" lines) and the meshes
  // handed over by SET_MESH, in order.
  std::string mesh_calls, needed;
  struct SetMesh {
    std::string name;
    std::vector<double> points;
    std::vector<std::int64_t> cells;
    std::string cell_type;
  };
  std::vector<SetMesh> set_meshes;

  std::string label() const {
    std::string s = "module '" + spec.name + "' (" + spec.exec;
    if (child.started()) s += ", pid " + std::to_string(child.pid());
    return s + ")";
  }
  const MeshDecl* mesh(const std::string& local) const {
    for (const auto& m : desc.meshes)
      if (m.name == local) return &m;
    return nullptr;
  }
};

class Links {
 public:
  using List = std::vector<std::unique_ptr<Link>>;

  Links(const SceneFile& file, const Scene& scene, const RunPosition& pos)
      : file_(file), scene_(scene), pos_(pos), ctx_(1), router_(ctx_, zmq::socket_type::router) {}

  // ---------------------------------------------------------------- start-up
  // Binds the socket and starts the scene's modules (only `only`, when not empty: floe replay).
  void launch(const std::string& only);
  // Waits for every module's HELLO and answers it (refusing a module started for another scene).
  void handshake();
  void describe();   // DESCRIBE: each module's Description
  void configure();  // CONFIGURE: each module's scene section
  void setup();      // SETUP: each module's stable time step

  // ---------------------------------------------------------------- messaging
  // Sends a request of type `t`; await() then expects its reply.
  void ask(Link& l, wire::Type t, wire::Header h = {}, std::span<OutBlock> blocks = {});
  // Receives the replies of every link in `pending` (each asked with ask()), storing each
  // into `sink`. Supervises the modules meanwhile: a module that dies, is stopped, reports
  // an error or does not answer in time ends the run with a message that names it.
  template <class Sink>
  void await(std::vector<Link*> pending, double timeout_s, Sink&& sink);

  Link* byName(const std::string& name);
  std::vector<Link*> all();
  std::size_t size() const { return links_.size(); }
  Link& at(std::size_t i) { return *links_.at(i); }
  List::iterator begin() { return links_.begin(); }
  List::iterator end() { return links_.end(); }

  [[noreturn]] void moduleFailed(Link& l, const std::string& what);
  // A module's ERROR message, phrased with the scene location when it names a key.
  [[noreturn]] void moduleError(Link& l, const wire::Header& h);
  void checkInterrupt();

  // ---------------------------------------------------------------- teardown
  bool tornDown() const { return torn_down_; }
  // Stops every module: a shutdown message to those connected, then SIGTERM / SIGKILL.
  void stop(const std::string& why);
  // After FINALIZE: the modules exit by themselves (killed after `wait_s`).
  void release(double wait_s);
  void markTornDown() { torn_down_ = true; }
  void removeSocketDir();

 private:
  void send(Link& l, wire::Header& h, std::span<OutBlock> blocks);
  // After `l` exited: the replies still on the way from the pending modules (a module exits
  // right after its FINALIZE reply) are taken as await() would; true when that of `l` came.
  // An ERROR (it may have said why before it went) is reported.
  template <class Sink>
  bool drainReplies(std::vector<Link*>& pending, Link& l, Sink&& sink);
  // A HELLO from `l`: refused when started for another scene, else answered.
  void answerHello(Link& l, const InMessage& msg);

  const SceneFile& file_;
  const Scene& scene_;
  const RunPosition& pos_;
  zmq::context_t ctx_;
  zmq::socket_t router_;
  std::unique_ptr<CurveGate> gate_;  // keyed endpoints only; joined before router_ closes
  std::string ipc_dir_;
  List links_;
  bool torn_down_ = false;
};

template <class Sink>
void Links::await(std::vector<Link*> pending, double timeout_s, Sink&& sink) {
  while (!pending.empty()) {
    checkInterrupt();
    std::optional<InMessage> msg;
    try {
      msg = receiveMessage(router_, true, 50);
    } catch (const PeerWireError& e) {
      Link* l = byName(e.peer());
      throw RunError((l ? l->label() : "peer '" + e.peer() + "'") + " sent a malformed message" + pos_.when() + ": " +
                     e.what());
    }
    if (msg) {
      Link* l = byName(msg->peer);
      if (!l) continue;  // a stray peer; modules are matched by name
      if (msg->header.type == static_cast<std::uint16_t>(wire::Type::Error)) moduleError(*l, msg->header);
      auto it = std::find(pending.begin(), pending.end(), l);
      if (it == pending.end() || msg->header.type != l->expect)
        throw RunError(l->label() + " sent an unexpected " + wire::typeName(msg->header.type) + " message" +
                       pos_.when());
      pending.erase(it);
      sink(*l, std::move(*msg));
      continue;
    }
    checkInterrupt();
    for (Link* l : pending) {
      std::string st = l->child.poll();
      if (!st.empty()) {
        // Its reply (a module exits right after FINALIZE) or its ERROR may still be on the
        // way: look for them briefly before calling it a failure.
        if (drainReplies(pending, *l, sink)) break;  // (pending changed: look again)
        moduleFailed(*l, st);
      }
      double waited = std::chrono::duration<double>(Clock::now() - l->asked).count();
      if (waited > timeout_s)
        moduleFailed(*l, "did not answer within " + fmtTime(timeout_s) + " s (health.timeout_s)");
    }
  }
}

template <class Sink>
bool Links::drainReplies(std::vector<Link*>& pending, Link& l, Sink&& sink) {
  auto until = Clock::now() + std::chrono::milliseconds(200);
  while (Clock::now() < until) {
    std::optional<InMessage> msg;
    try {
      msg = receiveMessage(router_, true, 20);
    } catch (...) {
      return false;
    }
    if (!msg) continue;
    Link* from = byName(msg->peer);
    if (!from) continue;
    if (msg->header.type == static_cast<std::uint16_t>(wire::Type::Error)) moduleError(*from, msg->header);
    auto it = std::find(pending.begin(), pending.end(), from);
    if (it == pending.end() || msg->header.type != from->expect) continue;
    pending.erase(it);
    sink(*from, std::move(*msg));
    if (from == &l) return true;
  }
  return false;
}

}  // namespace floe::orch
