// Health: a module that is killed, stopped or never connects ends the run within seconds with
// a message naming it; SIGTERM/SIGINT of floe do the same; no process is left behind, and
// results.h5 stays readable up to its last flush.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "floe/wire.hpp"
#include <zmq.hpp>

#include "helpers.hpp"

using namespace floe::test;

namespace {

// A private copy of the oscillator executable, so that counting its processes is not
// disturbed by other tests running at the same time.
std::string privateOscillator(const std::string& dir) {
  std::string exe = dir + "/floe-oscillator-" + std::to_string(getpid());
  std::filesystem::copy_file(bin("floe-oscillator"), exe, std::filesystem::copy_options::overwrite_existing);
  return exe;
}

// (Patterns for pkill use "--connec[t]" so that they do not match the shell running them.)
// Starts a long oscillators run in the background, waits, does `action` (a shell snippet with
// $FP the pid of floe), then waits for floe and prints its status and the seconds it took.
Result longRunWith(const std::string& dir, const std::string& exe, const std::string& action) {
  std::string cmd = "cd " + dir + " && (" + bin("floe") + " run " + source("configs/oscillators.yaml") + " --out " +
                    dir + "/out --quiet --set time.steps=1000000000 --set modules.left.exec=" + exe +
                    " --set modules.right.exec=" + exe + " --set output.interval=100 & FP=$!; sleep 2.5; " + action +
                    "; T0=$(date +%s%N); wait $FP; RC=$?; T1=$(date +%s%N); echo \"rc=$RC\"; "
                    "echo \"took_ms=$(( (T1 - T0) / 1000000 ))\")";
  return sh(cmd);
}

double took(const std::string& out) {
  auto p = out.find("took_ms=");
  return p == std::string::npos ? 1e9 : std::stod(out.substr(p + 8)) / 1000.0;
}

}  // namespace

TEST_CASE("SIGKILL of a module ends the run within seconds, naming the module", "[health]") {
  std::string dir = tempDir("kill");
  std::string exe = privateOscillator(dir);
  Result r = longRunWith(dir, exe, "pkill -KILL -f '" + exe + " --connec[t] .*--name right'");
  INFO(r.output);
  CHECK(r.output.find("rc=1") != std::string::npos);
  CHECK(r.output.find("module 'right' (" + exe) != std::string::npos);
  CHECK(r.output.find("was killed by signal 9 (SIGKILL) at step") != std::string::npos);
  CHECK(took(r.output) < 10.0);
  CHECK(countProcesses(exe) == 0);
  // results.h5 is readable up to its last flush.
  CHECK(readDataset(dir + "/out/results.h5", "/time").size() > 1);
  CHECK(!std::filesystem::exists(dir + "/out/summary.json"));
}

TEST_CASE("SIGSTOP of a module ends the run within seconds, naming the module", "[health]") {
  std::string dir = tempDir("stop");
  std::string exe = privateOscillator(dir);
  Result r = longRunWith(dir, exe, "pkill -STOP -f '" + exe + " --connec[t] .*--name left'");
  INFO(r.output);
  CHECK(r.output.find("rc=1") != std::string::npos);
  CHECK(r.output.find("module 'left'") != std::string::npos);
  CHECK(r.output.find("was stopped by signal 19 (SIGSTOP)") != std::string::npos);
  CHECK(took(r.output) < 10.0);
  CHECK(countProcesses(exe) == 0);
}

TEST_CASE("SIGTERM and SIGINT of floe stop the modules and exit non-zero", "[health]") {
  for (const char* sig : {"TERM", "INT"}) {
    std::string dir = tempDir(std::string("sig") + sig);
    std::string exe = privateOscillator(dir);
    Result r = longRunWith(dir, exe, std::string("kill -") + sig + " $FP");
    INFO(r.output);
    CHECK(r.output.find(std::string("interrupted by SIG") + sig) != std::string::npos);
    CHECK(r.output.find("rc=0") == std::string::npos);
    CHECK(took(r.output) < 10.0);
    CHECK(countProcesses(exe) == 0);
  }
}

TEST_CASE("a module executable that is not a floe module is reported", "[health]") {
  std::string dir = tempDir("notmodule");
  Result r = sh(bin("floe") + " run " + source("configs/oscillators.yaml") + " --out " + dir +
                "/out --quiet --set modules.left.exec=/bin/false");
  INFO(r.output);
  CHECK(r.status == 1);
  CHECK(r.output.find("module 'left' (/bin/false") != std::string::npos);
  CHECK(r.output.find("exited with status 1 before it connected") != std::string::npos);
  CHECK(!std::filesystem::exists(dir + "/out"));
}

TEST_CASE("a module started by hand over TCP joins the run", "[health]") {
  std::string dir = tempDir("tcp");
  int port = 20000 + getpid() % 20000;
  std::string ep = "tcp://127.0.0.1:" + std::to_string(port);
  std::string cmd = std::string("(") + bin("floe") + " run " + source("configs/oscillators.yaml") + " --out " + dir +
                    "/out --quiet --set time.steps=200 --set modules.right.connect=" + ep + " & FP=$!; sleep 1; " +
                    bin("floe-oscillator") + " --connect " + ep + " --name right; wait $FP; echo rc=$?)";
  Result r = sh(cmd);
  INFO(r.output);
  CHECK(r.output.find("rc=0") != std::string::npos);
  CHECK(readFile(dir + "/out/summary.json").find("\"steps\": 200") != std::string::npos);
}

TEST_CASE("a module started for another scene, or speaking another protocol, is refused at HELLO", "[health]") {
  std::string dir = tempDir("hello");
  int port = 20000 + (getpid() + 7) % 20000;
  std::string ep = "tcp://127.0.0.1:" + std::to_string(port);
  std::string base = bin("floe") + " run " + source("configs/oscillators.yaml") + " --out " + dir +
                     "/out --quiet --set time.steps=20 --set health.setup_timeout_s=20 --set modules.right.connect=" + ep;
  Result r = sh("(" + base + " & FP=$!; sleep 1; " + bin("floe-oscillator") + " --connect " + ep +
                " --name right --scene beam_fem; echo module_rc=$?; wait $FP; echo rc=$?)");
  INFO(r.output);
  CHECK(r.output.find("module 'right' (floe-oscillator) was refused at HELLO: it was started for scene 'beam_fem', "
                      "this run is scene 'oscillators'") != std::string::npos);
  CHECK(r.output.find("rc=1") != std::string::npos);

  // A peer speaking the old protocol version 1 (every block doubles, the cells too): a raw
  // DEALER sending a version-1 HELLO, as a module built before version 2 does.
  std::string log = dir + "/floe2.log";
  sh("(" + base + " > " + log + " 2>&1 &)");
  zmq::context_t ctx(1);
  zmq::socket_t dealer(ctx, zmq::socket_type::dealer);
  dealer.set(zmq::sockopt::routing_id, "right");
  dealer.set(zmq::sockopt::linger, 0);
  dealer.connect(ep);
  floe::wire::Header h;
  h.version = 1;
  h.type = static_cast<std::uint16_t>(floe::wire::Type::Hello);
  h.text = "oscillator\noscillators";
  std::string bytes;
  floe::wire::encodeHeader(h, bytes);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  dealer.send(zmq::buffer(bytes), zmq::send_flags::none);
  std::string out;
  for (int i = 0; i < 100 && out.find("refused") == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    out = readFile(log);
  }
  INFO(out);
  CHECK(floe::wire::kProtocolVersion == 2);
  CHECK(out.find("module 'right' (floe-oscillator) was refused at HELLO: wire: protocol version 1 received, this "
                 "build speaks 2 (the peer was built from an older floe: rebuild it from the same sources as this "
                 "one)") != std::string::npos);
}
