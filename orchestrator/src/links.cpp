#include "links.hpp"

#include <stdlib.h>
#include <string.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <set>
#include <thread>

#include "coupler.hpp"

namespace floe::orch {

using wire::Header;
using wire::Type;

// ---------------------------------------------------------------- messaging
void Links::send(Link& l, Header& h, std::span<OutBlock> blocks) {
  try {
    sendMessage(router_, h, blocks, &l.spec.name, &l.scratch);
  } catch (const zmq::error_t& e) {
    if (e.num() != EHOSTUNREACH || torn_down_) throw;
    // The module's connection is gone: say how the module ended, if it did.
    for (int i = 0; i < 100; ++i) {
      std::string st = l.child.poll();
      if (!st.empty()) moduleFailed(l, st);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    moduleFailed(l, "disconnected");
  }
}

void Links::ask(Link& l, Type t, Header h, std::span<OutBlock> blocks) {
  h.type = static_cast<std::uint16_t>(t);
  send(l, h, blocks);
  l.asked = Clock::now();
  l.expect = wire::replyOf(t);
}

Link* Links::byName(const std::string& name) {
  for (auto& l : links_)
    if (l->spec.name == name) return l.get();
  return nullptr;
}

std::vector<Link*> Links::all() {
  std::vector<Link*> v;
  for (auto& l : links_) v.push_back(l.get());
  return v;
}

void Links::moduleFailed(Link& l, const std::string& what) {
  throw ModuleFailure(l.label() + " " + what + pos_.when(), l.spec.name, pos_.step);
}

void Links::checkInterrupt() {
  int sig = g_interrupt_signal.load();
  if (sig) {
    const char* name = sigabbrev_np(sig);
    throw RunError(std::string("interrupted by SIG") + (name ? name : "?") + pos_.when() + "; modules stopped");
  }
}

void Links::moduleError(Link& l, const Header& h) {
  if (!h.name.empty()) throw RunError(file_.error(h.name, h.text) + " (reported by " + l.label() + ")");
  throw RunError(l.label() + " failed" + pos_.when() + ": " + h.text);
}

// ---------------------------------------------------------------- start-up
void Links::launch(const std::string& only) {
  router_.set(zmq::sockopt::linger, 0);
  router_.set(zmq::sockopt::router_mandatory, 1);
  router_.set(zmq::sockopt::sndhwm, 0);
  router_.set(zmq::sockopt::rcvhwm, 0);
  char tmpl[] = "/tmp/floe-XXXXXX";
  if (!mkdtemp(tmpl)) throw RunError("cannot create a temporary directory for the module sockets");
  ipc_dir_ = tmpl;
  std::string endpoint = "ipc://" + ipc_dir_ + "/orchestrator";
  router_.bind(endpoint);
  // Keyed endpoints (CURVE): the ZAP handler admits their directories' module keys; it is
  // running before the first of them is bound.
  for (const ModuleSpec& m : scene_.modules) {
    if ((!only.empty() && m.name != only) || m.keys.empty()) continue;
    if (!gate_) gate_ = std::make_unique<CurveGate>(ctx_);
    try {
      gate_->admit(m.connect, curve::admittedKeys(m.keys));
    } catch (const std::exception& e) {
      throw RunError(file_.error(m.path + ".keys", e.what()));
    }
  }
  if (gate_) gate_->start(router_);
  // The endpoints of modules started by hand: the plain ones first, then the keyed ones (a
  // bind takes the socket's options as they are: CURVE, floe's secret key, the ZAP domain).
  std::set<std::string> bound;
  for (bool keyed : {false, true})
    for (const ModuleSpec& m : scene_.modules) {
      if ((!only.empty() && m.name != only) || m.connect.empty() || m.keys.empty() == keyed ||
          bound.count(m.connect))
        continue;
      if (keyed) {
        try {
          router_.set(zmq::sockopt::curve_server, true);
          router_.set(zmq::sockopt::curve_secretkey, curve::readSecret(m.keys, curve::kServerName).secret_key);
          router_.set(zmq::sockopt::zap_domain, m.connect);
        } catch (const std::exception& e) {
          throw RunError(file_.error(m.path + ".keys", e.what()));
        }
      }
      try {
        router_.bind(m.connect);
      } catch (const zmq::error_t& e) {
        throw RunError(file_.error(m.path + ".connect", "cannot listen on " + m.connect + ": " + e.what()));
      }
      bound.insert(m.connect);
    }
  for (const ModuleSpec& m : scene_.modules) {
    if (!only.empty() && m.name != only) continue;
    auto l = std::make_unique<Link>();
    l->spec = m;
    if (!m.connect.empty()) {
      std::fprintf(stderr, "floe: waiting for module '%s': start it with  %s --connect %s --name %s%s\n",
                   m.name.c_str(), m.exec.c_str(), m.connect.c_str(), m.name.c_str(),
                   m.keys.empty() ? "" : (" --keys " + m.keys).c_str());
    } else {
      std::string searched;
      l->exe = findExecutable(m.exec, &searched);
      if (l->exe.empty())
        throw RunError(file_.error(m.path + ".exec", "executable '" + m.exec + "' not found (looked in " +
                                                         searched + ")"));
      std::vector<std::string> args{"--connect", endpoint, "--name", m.name, "--scene", scene_.name, "--supervised"};
      if (m.launcher.empty()) {
        l->child.start(l->exe, args);
      } else {
        // The launcher runs the module (it execs it, or supervises it and ends with it): floe
        // watches and signals the launcher's process.
        std::string launcher = findExecutable(m.launcher[0], &searched);
        if (launcher.empty())
          throw RunError(file_.error(m.path + ".launcher", "executable '" + m.launcher[0] + "' not found (looked in " +
                                                               searched + ")"));
        std::vector<std::string> words(m.launcher.begin() + 1, m.launcher.end());
        words.push_back(l->exe);
        words.insert(words.end(), args.begin(), args.end());
        l->child.start(launcher, words);
      }
    }
    links_.push_back(std::move(l));
  }
}

void Links::answerHello(Link& l, const InMessage& msg) {
  auto nl = msg.header.text.find('\n');
  std::string for_scene = nl == std::string::npos ? "" : msg.header.text.substr(nl + 1);
  if (!for_scene.empty() && for_scene != scene_.name) {
    Header refuse;
    refuse.type = static_cast<std::uint16_t>(Type::Error);
    refuse.text = "refused: started for scene '" + for_scene + "', this run is '" + scene_.name + "'";
    send(l, refuse, {});
    throw RunError(l.label() + " was refused at HELLO: it was started for scene '" + for_scene +
                   "', this run is scene '" + scene_.name + "'");
  }
  if (!l.spec.keys.empty()) {
    // The ZAP handler named the key the module presented: the shared `module` key, or its own.
    std::string why;
    if (msg.user_id.empty())
      why = "it connected without a CURVE key (not on " + l.spec.connect + ")";
    else if (msg.user_id != curve::kSharedModuleName && msg.user_id != l.spec.name)
      why = "it presented the key of module '" + msg.user_id + "' (" + l.spec.keys + "/" + msg.user_id + ".key)";
    if (!why.empty()) {
      Header refuse;
      refuse.type = static_cast<std::uint16_t>(Type::Error);
      refuse.text = "refused: " + why;
      send(l, refuse, {});
      throw RunError(l.label() + " was refused at HELLO: " + why);
    }
  }
  l.connected = true;
  Header h;
  h.type = wire::replyOf(Type::Hello);
  h.text = scene_.name;
  send(l, h, {});
}

void Links::handshake() {
  std::set<std::string> waiting;
  for (auto& l : links_) waiting.insert(l->spec.name);
  auto start = Clock::now();
  while (!waiting.empty()) {
    std::optional<InMessage> msg;
    try {
      msg = receiveMessage(router_, true, 50);
    } catch (const PeerWireError& e) {
      Link* l = byName(e.peer());
      throw RunError((l ? l->label() : "a module calling itself '" + e.peer() + "'") +
                     " was refused at HELLO: " + e.what());
    }
    if (msg) {
      Link* l = byName(msg->peer);
      if (!l || !waiting.count(msg->peer)) {
        std::fprintf(stderr, "floe: ignoring a connection from unknown module '%s'\n", msg->peer.c_str());
        continue;
      }
      if (msg->header.type == static_cast<std::uint16_t>(Type::Error)) moduleError(*l, msg->header);
      if (msg->header.type != static_cast<std::uint16_t>(Type::Hello))
        throw RunError(l->label() + " did not start with HELLO");
      answerHello(*l, *msg);
      waiting.erase(msg->peer);
      continue;
    }
    checkInterrupt();
    for (auto& l : links_) {
      if (!waiting.count(l->spec.name)) continue;
      std::string st = l->child.poll();
      if (!st.empty()) moduleFailed(*l, st + " before it connected");
      double waited = std::chrono::duration<double>(Clock::now() - start).count();
      double limit = l->spec.connect.empty() ? 30.0 : scene_.setup_timeout_s;
      if (waited > limit) {
        std::string refusal = gate_ ? gate_->lastRefusal() : "";
        moduleFailed(*l, "did not connect within " + fmtTime(limit) + " s" +
                             (refusal.empty() ? "" : " (floe refused " + refusal + ")"));
      }
    }
  }
}

void Links::describe() {
  for (auto& l : links_) ask(*l, Type::Describe);
  await(all(), scene_.timeout_s, [](Link& l, InMessage&& m) { l.desc = descriptionFromYaml(m.header.text); });
}

void Links::configure() {
  for (auto& l : links_) {
    Header h;
    h.name = l->spec.path;
    h.text = l->spec.section;
    ask(*l, Type::Configure, h);
  }
  await(all(), scene_.timeout_s, [](Link&, InMessage&&) {});
}

void Links::setup() {
  for (auto& l : links_) ask(*l, Type::Setup);
  await(all(), scene_.setup_timeout_s, [](Link& l, InMessage&& m) {
    l.stable_dt = m.header.dt;
  });
}

// ---------------------------------------------------------------- teardown
void Links::stop(const std::string& why) {
  torn_down_ = true;
  for (auto& l : links_) {
    if (l->connected && l->child.poll().empty()) {
      try {
        Header h;
        h.type = static_cast<std::uint16_t>(Type::Error);
        h.text = why;
        send(*l, h, {});
      } catch (...) {
      }
    }
  }
  for (auto& l : links_) l->child.waitExit(l->connected ? 1.0 : 0.0);
}

void Links::release(double wait_s) {
  for (auto& l : links_) {
    l->connected = false;
    l->child.waitExit(wait_s);
  }
}

void Links::removeSocketDir() {
  if (!ipc_dir_.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(ipc_dir_, ec);
  }
}

}  // namespace floe::orch
