#include "floe/runner.hpp"

#include <cxxopts.hpp>
#include <hdf5.h>

#include <csignal>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "floe/cells.hpp"
#include "floe/channel.hpp"
#include "floe/curve.hpp"
#include "floe/wire.hpp"

namespace floe {

namespace {

using wire::Header;
using wire::Type;

struct WrittenField {
  std::string mesh, field, block;  // block = "mesh.field"
  int components = 3;
  std::size_t points = 0;
  bool needed = true;
  SendBuffer buffer;
};

class Runner {
 public:
  Runner(Module& m, std::string name, std::string scene, bool supervised, std::string keys)
      : module_(m), name_(std::move(name)), scene_(std::move(scene)), supervised_(supervised), keys_(std::move(keys)) {}

  int serve(const std::string& endpoint) {
    tuneAllocator();
    description_ = module_.describe();
    zmq::context_t ctx(1);
    zmq::socket_t sock(ctx, zmq::socket_type::dealer);
    sock.set(zmq::sockopt::routing_id, name_);
    sock.set(zmq::sockopt::linger, 2000);
    std::string key_file;
    if (!keys_.empty()) {
      // CURVE: floe's public key (the module talks to that floe only) and the module's own pair,
      // its instance's if the directory has one, else the shared `module` pair.
      std::string own = std::filesystem::exists(std::filesystem::path(keys_) / (name_ + ".key_secret"))
                            ? name_
                            : curve::kSharedModuleName;
      key_file = keys_ + "/" + own + ".key";
      curve::KeyPair server = curve::readPublic(keys_, curve::kServerName);
      curve::KeyPair mine = curve::readSecret(keys_, own);
      sock.set(zmq::sockopt::curve_serverkey, server.public_key);
      sock.set(zmq::sockopt::curve_publickey, mine.public_key);
      sock.set(zmq::sockopt::curve_secretkey, mine.secret_key);
    }
    // Until the orchestrator answers HELLO, a failed handshake (a refused key, encryption on
    // one end only) ends the module with a message instead of endless silent reconnects.
    const char* monitor_ep = "inproc://floe-module-monitor";
    if (zmq_socket_monitor(sock.handle(), monitor_ep,
                           ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL | ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL |
                               ZMQ_EVENT_HANDSHAKE_FAILED_AUTH) != 0)
      throw zmq::error_t();
    zmq::socket_t monitor(ctx, zmq::socket_type::pair);
    monitor.set(zmq::sockopt::linger, 0);
    monitor.connect(monitor_ep);
    sock.connect(endpoint);
    socket_ = &sock;

    Header hello;
    hello.type = static_cast<std::uint16_t>(Type::Hello);
    hello.name = name_;
    hello.text = description_.kind + "\n" + scene_;  // the orchestrator refuses another scene
    send(hello);

    int closed_in_handshake = 0;
    while (true) {
      std::optional<InMessage> msg;
      try {
        msg = receiveMessage(sock, false, accepted_ ? 1000 : 100);
      } catch (const wire::WireError& e) {
        return fail(e.what(), "");
      }
      if (!accepted_ && !msg) {
        std::string why = handshakeFailure(monitor, endpoint, key_file, closed_in_handshake);
        if (!why.empty()) return failUnconnected(why);
        continue;
      }
      if (!msg) continue;
      if (!accepted_) {
        accepted_ = true;
        zmq_socket_monitor(sock.handle(), nullptr, 0);
        monitor.close();
        if (msg->header.type == static_cast<std::uint16_t>(Type::Error)) {  // HELLO refused
          if (supervised_) return 1;  // the orchestrator says why
          std::string text = msg->header.text.rfind("refused: ", 0) == 0 ? msg->header.text.substr(9) : msg->header.text;
          return failUnconnected("floe at " + endpoint + " refused this module: " + text);
        }
      }
      try {
        if (!handle(*msg)) return 0;
      } catch (const ConfigError& e) {
        return fail(e.message(), e.keyPath());
      } catch (const std::exception& e) {
        return fail(e.what(), "");
      }
    }
  }

 private:
  void send(Header& h, std::span<OutBlock> blocks = {}) { sendMessage(*socket_, h, blocks, nullptr, &scratch_); }

  void reply(Type t, Header h = {}, std::span<OutBlock> blocks = {}) {
    h.type = wire::replyOf(t);
    send(h, blocks);
  }

  // The monitor's handshake failures so far, in words ("" while none is final). A connection
  // closed in the handshake without detail is final after 10 (about 1 s of reconnects).
  std::string handshakeFailure(zmq::socket_t& monitor, const std::string& endpoint, const std::string& key_file,
                               int& closed) {
    while (true) {
      zmq::message_t head, where;
      if (!monitor.recv(head, zmq::recv_flags::dontwait)) return "";
      (void)monitor.recv(where, zmq::recv_flags::none);
      if (head.size() < 6) continue;
      std::uint16_t event;
      std::uint32_t value;
      std::memcpy(&event, head.data(), 2);
      std::memcpy(&value, static_cast<const char*>(head.data()) + 2, 4);
      std::string at = "floe at " + endpoint;
      if (event == ZMQ_EVENT_HANDSHAKE_FAILED_AUTH)
        return at + " refused this module's key (" + key_file +
               " is not one of the module keys in the scene's keys: directory)";
      if (event == ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL && value == ZMQ_PROTOCOL_ERROR_ZMTP_MECHANISM_MISMATCH)
        return keys_.empty() ? at + " requires CURVE keys: start the module with --keys DIR (the scene's keys: "
                                    "directory, or a copy of it without floe.key_secret)"
                             : at + " uses no keys (the scene names no keys: for this module): start it without --keys";
      if (event == ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL)
        return at + ": " + curve::handshakeFailure(event, static_cast<int>(value));
      // Which end detects a mismatch first is a race: a plain module may only ever see the
      // connection closed, and so may a module holding another floe's public key.
      if (++closed >= 10)
        return at + " closed the connection in the handshake " + std::to_string(closed) + " times: " +
               (keys_.empty() ? "it requires CURVE keys: start the module with --keys DIR"
                              : keys_ + "/floe.key is not that floe's public key (keys from another `floe keys`?), "
                                        "or that floe uses no keys for this module");
    }
  }

  // A failure before the orchestrator ever answered: said here, whoever started the module.
  int failUnconnected(const std::string& message) {
    std::fprintf(stderr, "%s (%s): error: %s\n", name_.c_str(), description_.kind.c_str(), message.c_str());
    return 1;
  }

  int fail(const std::string& message, const std::string& key) {
    // A module started by the orchestrator leaves the reporting to it (one message, with the
    // scene's file and line); one started by hand also says it here.
    if (!supervised_)
      std::fprintf(stderr, "%s (%s): error: %s%s\n", name_.c_str(), description_.kind.c_str(),
                   key.empty() ? "" : (key + ": ").c_str(), message.c_str());
    try {
      Header h;
      h.type = static_cast<std::uint16_t>(Type::Error);
      h.name = key;
      h.text = message;
      send(h);
    } catch (...) {
    }
    return 1;
  }

  bool handle(InMessage& msg) {
    const Header& in = msg.header;
    if (in.type == wire::replyOf(Type::Hello)) return true;  // the orchestrator accepted our HELLO
    auto type = static_cast<Type>(in.type);
    switch (type) {
      case Type::Hello:  // the orchestrator's answer to our HELLO
        return true;
      case Type::Describe: {
        Header h;
        h.text = descriptionToYaml(description_);
        reply(type, h);
        return true;
      }
      case Type::Configure: {
        YAML::Node node = parseYaml(in.text, in.name);
        Params p(node, in.name);
        module_.configure(p);
        p.finish();
        reply(type);
        return true;
      }
      case Type::Setup: {
        module_.setup();
        Header h;
        h.dt = module_.stableTimeStep();
        for (const MeshDecl& m : description_.meshes) {
          meshes_[m.name] = module_.couplingMesh(m.name);
          for (const FieldDecl& f : m.fields) {
            if (!f.written) continue;
            auto w = std::make_unique<WrittenField>();
            w->mesh = m.name;
            w->field = f.name;
            w->block = m.name + "." + f.name;
            w->components = f.components;
            w->points = meshes_[m.name].pointCount();
            written_.push_back(std::move(w));
          }
        }
        reply(type, h);
        return true;
      }
      case Type::SetMesh: {
        CouplingMesh m;
        m.cell_type = in.text;
        if (in.blocks.size() != 2) throw std::runtime_error("SET_MESH needs blocks points and cells");
        const int k = cells::nodeCount(cells::parseName(m.cell_type, "SET_MESH " + in.name));
        if (in.blocks[1].components != static_cast<std::uint32_t>(k))
          throw std::runtime_error("SET_MESH " + in.name + ": cells block has " +
                                   std::to_string(in.blocks[1].components) + " nodes per cell, a " +
                                   (m.cell_type.empty() ? std::string("point") : m.cell_type) + " has " +
                                   std::to_string(k));
        auto p = msg.block(0);
        m.points.assign(p.begin(), p.end());
        auto c = msg.integers(1);
        if (!m.cell_type.empty()) m.cells.assign(c.begin(), c.end());
        module_.adoptMesh(in.name, m);
        meshes_[in.name] = module_.couplingMesh(in.name);
        for (auto& w : written_)
          if (w->mesh == in.name) w->points = meshes_[in.name].pointCount();
        reply(type);
        return true;
      }
      case Type::GetMesh: {
        auto it = meshes_.find(in.name);
        if (it == meshes_.end()) throw std::runtime_error("no coupling mesh named '" + in.name + "'");
        const CouplingMesh& m = it->second;
        const int k = cells::nodeCount(cells::parseName(m.cell_type, "coupling mesh '" + in.name + "'"));
        if (m.cells.size() % static_cast<std::size_t>(k) != 0)
          throw std::runtime_error("coupling mesh '" + in.name + "': " + std::to_string(m.cells.size()) +
                                   " cell node indices, not a multiple of " + std::to_string(k) + " (" +
                                   m.cell_type + ")");
        Header h;
        h.text = m.cell_type;
        OutBlock blocks[2] = {{"points", 3, nullptr, m.points},
                              OutBlock::integers("cells", static_cast<std::uint32_t>(k), m.cells)};
        reply(type, h, blocks);
        return true;
      }
      case Type::Initialize: {
        // text: the written fields some other module reads, one "mesh.field" per line.
        std::set<std::string> needed;
        std::istringstream lines(in.text);
        for (std::string l; std::getline(lines, l);) if (!l.empty()) needed.insert(l);
        for (auto& w : written_) {
          w->needed = needed.count(w->block) > 0;
          w->buffer.resize(w->needed ? w->points * w->components : 0);
        }
        meshes_.clear();
        module_.initialize(in.dt);
        replyStep(type, 0, 0.0);
        return true;
      }
      case Type::Step: {
        for (std::size_t i = 0; i < in.blocks.size(); ++i) {
          const std::string& b = in.blocks[i].name;
          if (b == "global") {
            updateGlobals(in.text, msg.block(i));
            continue;
          }
          auto dot = b.find('.');
          if (dot == std::string::npos) throw std::runtime_error("STEP block without mesh.field name: " + b);
          module_.readData(b.substr(0, dot), b.substr(dot + 1), msg.block(i));
        }
        StepInfo info{in.step, in.time, in.dt, &globals_, (in.aux & wire::kStepScalarsUnrecorded) == 0};
        module_.advance(info);
        replyStep(type, in.step + 1, in.time + in.dt);
        return true;
      }
      case Type::Output: {
        OutputRequest r{in.name, in.text, in.step, in.time, static_cast<int>(in.aux & 0xffffffffu),
                        (in.aux >> 63) != 0};
        module_.writeOutput(r);
        reply(type);
        return true;
      }
      case Type::Checkpoint:
        module_.saveCheckpoint(in.name);
        reply(type);
        return true;
      case Type::Restore:
        module_.restoreCheckpoint(in.name);
        reply(type);
        return true;
      case Type::Finalize: {
        std::map<std::string, double> results = module_.finalize();
        Header h;
        std::vector<double> values;
        for (const auto& [k, v] : results) {
          h.text += k + "\n";
          values.push_back(v);
        }
        OutBlock block{"results", 1, nullptr, values};
        reply(type, h, std::span<OutBlock>(&block, 1));
        return false;
      }
      case Type::Error:  // the orchestrator ends the run (it reports why itself)
        return false;
    }
    throw std::runtime_error(std::string("unexpected message ") + wire::typeName(in.type));
  }

  void updateGlobals(const std::string& names, std::span<const double> values) {
    std::istringstream lines(names);
    std::size_t i = 0;
    for (std::string l; std::getline(lines, l) && i < values.size(); ++i) globals_[l] = values[i];
  }

  void replyStep(Type type, std::uint64_t step, double time) {
    blocks_.clear();
    for (auto& w : written_) {
      if (!w->needed) continue;
      module_.writeData(w->mesh, w->field, w->buffer.writable());
      blocks_.push_back({w->block, static_cast<std::uint32_t>(w->components), &w->buffer, {}});
    }
    scalars_.clear();
    module_.scalars(scalars_);
    if (scalars_.names() != scalar_names_) {
      scalar_names_ = scalars_.names();
      scalar_text_.clear();
      for (const auto& n : scalar_names_) scalar_text_ += n + "\n";
    }
    blocks_.push_back({"scalars", 1, nullptr, scalars_.values()});
    Header h;
    h.step = step;
    h.time = time;
    h.text = scalar_text_;
    reply(type, h, blocks_);
  }

  Module& module_;
  std::string name_;
  std::string scene_;
  bool supervised_ = false;
  std::string keys_;       // --keys DIR: CURVE (floe/curve.hpp)
  bool accepted_ = false;  // the orchestrator answered (anything): the handshake is done
  Description description_;
  zmq::socket_t* socket_ = nullptr;
  std::string scratch_;
  std::map<std::string, CouplingMesh> meshes_;
  std::vector<std::unique_ptr<WrittenField>> written_;
  std::vector<OutBlock> blocks_;
  Scalars scalars_;
  std::vector<std::string> scalar_names_;
  std::string scalar_text_;
  std::map<std::string, double> globals_;
};

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

int runModuleMain(Module& module, int argc, char** argv) {
  std::string prog = argc > 0 ? argv[0] : "floe-module";
  // A file-size limit (ulimit -f) makes a write fail with EFBIG, reported with the file's name,
  // instead of killing the module with SIGXFSZ.
  signal(SIGXFSZ, SIG_IGN);
  // HDF5 failures are reported as the module's errors, naming the file, without HDF5's error
  // stack; the library is not shut down at exit, where HDF5 1.10 crashes on a file whose close
  // failed after a failed write (the module's writers close their files themselves).
  H5dont_atexit();
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  cxxopts::Options opts(prog, "floe module process (started by `floe run`, or by hand with --connect)");
  opts.add_options()("connect", "orchestrator endpoint (ipc://PATH or tcp://HOST:PORT)",
                     cxxopts::value<std::string>())(
      "name", "instance name in the scene (default: the module kind)", cxxopts::value<std::string>())(
      "describe", "print the module's description as JSON and exit")(
      "check", "validate a YAML file holding this module's section and exit", cxxopts::value<std::string>())(
      "prefix", "key path of that section in the scene, for messages", cxxopts::value<std::string>())(
      "scene", "the scene this module is started for (refused by an orchestrator running another)",
      cxxopts::value<std::string>())(
      "keys", "CURVE key directory (floe keys DIR): floe.key and this module's pair", cxxopts::value<std::string>())(
      "supervised", "started by the orchestrator: errors are reported through it only")("h,help",
                                                                                                    "show help");
  cxxopts::ParseResult args;
  try {
    args = opts.parse(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n%s", prog.c_str(), e.what(), opts.help().c_str());
    return 2;
  }
  if (args.count("help")) {
    std::cout << opts.help();
    return 0;
  }
  if (args.count("describe")) {
    std::cout << descriptionToJson(module.describe()) << "\n";
    return 0;
  }
  if (args.count("check")) {
    std::string file = args["check"].as<std::string>();
    std::string prefix = args.count("prefix") ? args["prefix"].as<std::string>() : "";
    try {
      YAML::Node node = parseYaml(readFile(file), file);
      Params p(node, prefix);
      for (const char* k : kOrchestratorModuleKeys)  // floe's keys, which floe strips in a run
        if (p.has(k)) p.accept(k);
      module.configure(p);
      p.finish();
      std::printf("%s: valid\n", file.c_str());
      return 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", file.c_str(), e.what());
      return 1;
    }
  }
  if (!args.count("connect")) {
    std::fprintf(stderr, "%s: --connect ENDPOINT is required (or --describe / --check FILE)\n", prog.c_str());
    return 2;
  }
  std::string name = args.count("name") ? args["name"].as<std::string>() : module.describe().kind;
  Runner runner(module, name, args.count("scene") ? args["scene"].as<std::string>() : "",
                args.count("supervised") > 0, args.count("keys") ? args["keys"].as<std::string>() : "");
  try {
    return runner.serve(args["connect"].as<std::string>());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: fatal: %s\n", name.c_str(), e.what());
    return 1;
  }
}

}  // namespace floe
