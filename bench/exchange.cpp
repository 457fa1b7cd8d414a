// floe-bench exchange: the cost of one coupled step on the wire.
//
// Starts 1 or 3 echo modules (this executable, `floe-bench serve-echo`, run by the shared
// module runner exactly like a physics module), and drives them with the orchestrator's
// channel layer: each step sends a field of N doubles to every module and waits for all the
// echoed fields (copied through the module's readData/writeData). Beside it, in the same run,
// a bare ZeroMQ ROUTER/DEALER echo over ipc with the same payloads: the difference is floe's
// own overhead. Prints one JSON object; it never passes or fails on time.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "bench.hpp"
#include "floe/channel.hpp"
#include "floe/json.hpp"
#include "floe/runner.hpp"
#include "process.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using floe::wire::Header;
using floe::wire::Type;

// A module that returns what it is given: mesh "data", reads "in", writes "out".
class Echo final : public floe::Module {
 public:
  floe::Description describe() const override {
    return {"echo", "benchmark echo module", {{"data", {{"in", 3, false, floe::FieldTiming::State, false, ""},
                                                       {"out", 3, true, floe::FieldTiming::State, false, ""}}}},
            {}};
  }
  void configure(const floe::Params& p) override { points_ = p.integer("points", 1, 1, 100000000); }
  void setup() override { data_.assign(3 * points_, 0.0); }
  floe::CouplingMesh couplingMesh(const std::string&) override {
    floe::CouplingMesh m;
    m.points.assign(3 * points_, 0.0);
    return m;
  }
  void readData(const std::string&, const std::string&, std::span<const double> v) override {
    std::copy(v.begin(), v.end(), data_.begin());
  }
  void advance(const floe::StepInfo&) override {}
  void writeData(const std::string&, const std::string&, std::span<double> v) override {
    std::copy(data_.begin(), data_.end(), v.begin());
  }

 private:
  long long points_ = 1;
  std::vector<double> data_;
};

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  std::size_t i = static_cast<std::size_t>(p * (v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

struct Stats {
  double median_us, p99_us;
};

Stats stats(const std::vector<double>& s) { return {percentile(s, 0.5) * 1e6, percentile(s, 0.99) * 1e6}; }

// The driver side: a ROUTER and `count` echo modules.
class Driver {
 public:
  Driver(int count, long long points, const std::string& dir) : router_(ctx_, zmq::socket_type::router) {
    router_.set(zmq::sockopt::linger, 0);
    router_.set(zmq::sockopt::router_mandatory, 1);
    std::string ep = "ipc://" + dir + "/bench-" + std::to_string(count) + "-" + std::to_string(points);
    router_.bind(ep);
    std::string self = floe::orch::selfDirectory() + "/floe-bench";
    for (int i = 0; i < count; ++i) {
      names_.push_back("echo" + std::to_string(i));
      children_.emplace_back();
      children_.back().start(self, {"serve-echo", "--connect", ep, "--name", names_.back()});
    }
    for (int i = 0; i < count; ++i) expect(Type::Hello, false);
    for (const auto& n : names_) {
      Header h;
      h.type = floe::wire::replyOf(Type::Hello);
      floe::sendMessage(router_, h, {}, &n);
    }
    Header cfg;
    cfg.name = "modules.echo";
    cfg.text = "points: " + std::to_string(points) + "\n";
    all(Type::Configure, cfg);
    all(Type::Setup, {});
    Header init;
    init.text = "data.out\n";
    all(Type::Initialize, init);
    buffer_.resize(3 * points);
    auto w = buffer_.writable();
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = static_cast<double>(i);
  }

  ~Driver() {
    for (const auto& n : names_) {
      Header h;
      h.type = static_cast<std::uint16_t>(Type::Error);
      h.text = "benchmark finished";
      try {
        floe::sendMessage(router_, h, {}, &n);
      } catch (...) {
      }
    }
    for (auto& c : children_) c.waitExit(2.0);
  }

  // One coupled step: the field to every module, all echoes back. Seconds.
  double step(std::uint64_t n) {
    auto t0 = Clock::now();
    floe::OutBlock block{"data.in", 3, &buffer_, {}};
    for (const auto& name : names_) {
      Header h;
      h.type = static_cast<std::uint16_t>(Type::Step);
      h.step = n;
      floe::sendMessage(router_, h, std::span<floe::OutBlock>(&block, 1), &name, &scratch_);
    }
    for (std::size_t i = 0; i < names_.size(); ++i) {
      auto m = floe::receiveMessage(router_, true, 10000);
      if (!m || m->header.type != floe::wire::replyOf(Type::Step)) throw std::runtime_error("echo module failed");
      auto v = m->block(0);
      if (v.size() != buffer_.size() || v.back() != buffer_.view().back()) throw std::runtime_error("echo mismatch");
    }
    return std::chrono::duration<double>(Clock::now() - t0).count();
  }

 private:
  void expect(Type t, bool reply) {
    auto m = floe::receiveMessage(router_, true, 10000);
    std::uint16_t want = reply ? floe::wire::replyOf(t) : static_cast<std::uint16_t>(t);
    if (!m || m->header.type != want) throw std::runtime_error("echo module did not answer");
  }
  void all(Type t, Header h) {
    h.type = static_cast<std::uint16_t>(t);
    for (const auto& n : names_) floe::sendMessage(router_, h, {}, &n);
    for (std::size_t i = 0; i < names_.size(); ++i) expect(t, true);
  }

  zmq::context_t ctx_{1};
  zmq::socket_t router_;
  std::vector<std::string> names_;
  std::vector<floe::orch::Child> children_;
  floe::SendBuffer buffer_;
  std::string scratch_;
};

// Bare ZeroMQ: ROUTER/DEALER echo over ipc, one thread per side, raw frames.
std::vector<double> bareZmq(long long doubles, int steps, const std::string& dir) {
  zmq::context_t ctx(1);
  zmq::socket_t router(ctx, zmq::socket_type::router);
  std::string ep = "ipc://" + dir + "/bare-" + std::to_string(doubles);
  router.bind(ep);
  std::thread echo([&] {
    zmq::context_t c2(1);
    zmq::socket_t dealer(c2, zmq::socket_type::dealer);
    dealer.set(zmq::sockopt::routing_id, "e");
    dealer.connect(ep);
    dealer.send(zmq::str_buffer("hi"), zmq::send_flags::none);
    for (int i = 0; i < steps; ++i) {
      zmq::message_t m;
      (void)dealer.recv(m);
      dealer.send(m, zmq::send_flags::none);
    }
  });
  zmq::message_t id, hi;
  (void)router.recv(id);
  (void)router.recv(hi);
  std::vector<double> payload(static_cast<std::size_t>(doubles), 1.0), times;
  for (int i = 0; i < steps; ++i) {
    auto t0 = Clock::now();
    router.send(zmq::buffer(id.to_string()), zmq::send_flags::sndmore);
    router.send(zmq::buffer(payload), zmq::send_flags::none);
    zmq::message_t rid, back;
    (void)router.recv(rid);
    (void)router.recv(back);
    times.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  echo.join();
  return times;
}

int exchangeBench(int argc, char** argv) {
  int steps = 2000;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--steps") && i + 1 < argc) steps = std::max(10, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--help")) {
      std::printf("floe-bench exchange [--steps N]   (N round trips per case, default 2000; fewer for 3e5)\n");
      return 0;
    } else {
      std::fprintf(stderr, "floe-bench exchange: unknown option %s\n", argv[i]);
      return 2;
    }
  }
  floe::tuneAllocator();
  char tmpl[] = "/tmp/floe-bench-XXXXXX";
  if (!mkdtemp(tmpl)) return 1;
  std::string dir = tmpl;
  floe::json::Value cases = floe::json::Value::array();
  for (long long doubles : {3LL, 3000LL, 300000LL}) {
    int n = doubles >= 300000 ? std::max(10, steps / 10) : steps;
    std::vector<double> bare = bareZmq(doubles, n + 20, dir);
    bare.erase(bare.begin(), bare.begin() + 20);
    Stats b = stats(bare);
    for (int modules : {1, 3}) {
      Driver d(modules, doubles / 3, dir);
      for (int i = 0; i < 20; ++i) d.step(static_cast<std::uint64_t>(i));  // warm-up
      std::vector<double> t;
      for (int i = 0; i < n; ++i) t.push_back(d.step(static_cast<std::uint64_t>(i + 20)));
      Stats s = stats(t);
      cases.push_back({{"doubles", doubles},
                       {"modules", modules},
                       {"steps", n},
                       {"median_us", s.median_us},
                       {"p99_us", s.p99_us},
                       {"bare_zmq_median_us", b.median_us},
                       {"bare_zmq_p99_us", b.p99_us},
                       {"overhead_median_us", s.median_us - modules * b.median_us}});
    }
  }
  floe::json::Value out = {{"benchmark", "exchange"}, {"transport", "ipc"}, {"cases", std::move(cases)}};
  std::printf("%s\n", floe::json::text(out).c_str());
  std::filesystem::remove_all(dir);
  return 0;
}

int serveEcho(int argc, char** argv) {
  Echo e;
  return floe::runModuleMain(e, argc, argv);
}

}  // namespace

FLOE_BENCH("exchange", "round-trip time of one coupled step (1 and 3 modules; 3, 3e3, 3e5 doubles)", exchangeBench);
FLOE_BENCH("serve-echo", "(internal) the echo module that `exchange` starts", serveEcho);
