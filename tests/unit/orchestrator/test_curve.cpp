// Links between floe and modules on other hosts (issue 15, part 6; docs/running.md "Modules
// on other hosts"): `floe keys`, CURVE on a keyed endpoint, the refusals with their messages,
// and plain tcp allowed only on loopback or with insecure: true. On loopback, as a user would
// run it: floe in the background, the module started by hand with --connect.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>
#include <zmq.h>

#include <filesystem>
#include <string>

#include "helpers.hpp"

using namespace floe::test;

namespace {

// The quoted value of `key = "..."` in a key file.
std::string keyField(const std::string& file, const std::string& key) {
  std::string text = readFile(file);
  auto p = text.find(key + " = \"");
  REQUIRE(p != std::string::npos);
  p += key.size() + 4;
  return text.substr(p, text.find('"', p) - p);
}

// A module host's key directory: floe's public key from `floe_dir`, and as the pair named
// `as` the pair `pair` of `pair_dir` (a foreign key, or another module's key).
void hostKeys(const std::string& dir, const std::string& floe_dir, const std::string& pair_dir,
              const std::string& pair, const std::string& as) {
  std::filesystem::create_directories(dir);
  std::filesystem::copy(floe_dir + "/floe.key", dir + "/floe.key");
  std::filesystem::copy(pair_dir + "/" + pair + ".key", dir + "/" + as + ".key");
  std::filesystem::copy(pair_dir + "/" + pair + ".key_secret", dir + "/" + as + ".key_secret");
}

int mode(const std::string& path) {
  struct stat st {};
  REQUIRE(stat(path.c_str(), &st) == 0);
  return st.st_mode & 0777;
}

std::string port(int offset) { return std::to_string(20000 + (getpid() * 7 + offset) % 20000); }

// floe runs the oscillator scene with `right` started by hand on `ep`, keyed with `keys`; the
// module is started 1 s later with `module_args`. The output of both, and their exit codes.
Result handRun(const std::string& dir, const std::string& ep, const std::string& keys, const std::string& module_args) {
  std::string floe = bin("floe") + " run " + source("configs/oscillators.yaml") + " --out " + dir +
                     "/out --quiet --set time.steps=50 --set health.setup_timeout_s=4 --set modules.right.connect=" +
                     ep + (keys.empty() ? "" : " --set modules.right.keys=" + keys);
  return sh("cd " + dir + " && (" + floe + " & FP=$!; sleep 1; timeout 30 " + bin("floe-oscillator") +
            " --connect " + ep + " --name right " + module_args + "; echo module_rc=$?; wait $FP; echo floe_rc=$?)");
}

}  // namespace

TEST_CASE("floe keys writes CURVE key pairs that libzmq accepts, secrets private, never overwritten", "[curve]") {
  std::string dir = tempDir("keys");
  std::string k = dir + "/k";
  Result r = sh(bin("floe") + " keys " + k);
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(mode(k) == 0700);
  for (const char* name : {"floe", "module"}) {
    std::string pub = k + "/" + name + ".key", sec = pub + "_secret";
    CHECK(mode(sec) == 0600);
    CHECK(mode(pub) == 0644);
    // Independent check: libzmq derives the public key from the secret one.
    std::string secret = keyField(sec, "secret-key");
    char derived[41];
    REQUIRE(secret.size() == 40);
    REQUIRE(zmq_curve_public(derived, secret.c_str()) == 0);
    CHECK(keyField(pub, "public-key") == derived);
    CHECK(keyField(sec, "public-key") == derived);
  }
  CHECK(keyField(k + "/floe.key", "public-key") != keyField(k + "/module.key", "public-key"));

  std::string floe_before = readFile(k + "/floe.key_secret");
  Result again = sh(bin("floe") + " keys " + k);
  CHECK(again.status == 1);
  CHECK(again.output.find("module.key: exists (floe keys never overwrites a key)") != std::string::npos);

  Result named = sh(bin("floe") + " keys " + k + " --names left,right");
  INFO(named.output);
  CHECK(named.status == 0);
  CHECK(std::filesystem::exists(k + "/left.key_secret"));
  CHECK(std::filesystem::exists(k + "/right.key"));
  CHECK(readFile(k + "/floe.key_secret") == floe_before);  // floe's pair is kept

  CHECK(sh(bin("floe") + " keys " + k + " --names floe").status == 2);
  CHECK(sh(bin("floe") + " keys").status == 2);
}

TEST_CASE("a module with the scene's keys joins over CURVE; the run equals the plain one", "[curve]") {
  std::string dir = tempDir("curve-run");
  REQUIRE(sh(bin("floe") + " keys " + dir + "/k").status == 0);
  Result r = handRun(dir, "tcp://127.0.0.1:" + port(1), "k", "--keys k");
  INFO(r.output);
  CHECK(r.output.find("module_rc=0") != std::string::npos);
  CHECK(r.output.find("floe_rc=0") != std::string::npos);
  CHECK(r.output.find("--name right --keys k") != std::string::npos);  // floe's hint names the keys
  // The trajectory is that of the same scene with every module started by floe: encryption
  // changes no result.
  Result plain = sh(bin("floe") + " run " + source("configs/oscillators.yaml") + " --out " + dir +
                    "/plain --quiet --set time.steps=50");
  REQUIRE(plain.status == 0);
  for (const char* path : {"/right/u4", "/left/u4", "/exchange1/received_x"}) {
    auto a = readDataset(dir + "/out/results.h5", path), b = readDataset(dir + "/plain/results.h5", path);
    REQUIRE(a.size() == 51);
    CHECK(a == b);
  }
}

TEST_CASE("a keyed endpoint refuses a foreign key, another floe's keys, a plain module and another module's key",
          "[curve]") {
  std::string dir = tempDir("curve-refuse");
  REQUIRE(sh(bin("floe") + " keys " + dir + "/k --names left").status == 0);
  REQUIRE(sh(bin("floe") + " keys " + dir + "/other").status == 0);
  std::string ep = "tcp://127.0.0.1:" + port(2);
  std::string did_not = "module 'right' (floe-oscillator) did not connect within 4 s (floe refused a connection on " + ep;

  SECTION("a module key that is not in the scene's directory") {
    hostKeys(dir + "/foreign", dir + "/k", dir + "/other", "module", "module");
    Result r = handRun(dir, ep, "k", "--keys foreign");
    INFO(r.output);
    CHECK(r.output.find("floe at " + ep + " refused this module's key (foreign/module.key is not one of the module "
                        "keys in the scene's keys: directory)") != std::string::npos);
    CHECK(r.output.find(did_not + " from 127.0.0.1: its key " + keyField(dir + "/other/module.key", "public-key") +
                        " is not one of the module keys") != std::string::npos);
    CHECK(r.output.find("module_rc=1") != std::string::npos);
    CHECK(r.output.find("floe_rc=1") != std::string::npos);
  }
  SECTION("keys made for another floe") {
    Result r = handRun(dir, ep, "k", "--keys other");
    INFO(r.output);
    CHECK(r.output.find("other/floe.key is not that floe's public key") != std::string::npos);
    CHECK(r.output.find(did_not + ": the CURVE handshake failed: the client does not have this server's public key") !=
          std::string::npos);
    CHECK(r.output.find("module_rc=1") != std::string::npos);
    CHECK(r.output.find("floe_rc=1") != std::string::npos);
  }
  SECTION("a plain module on a keyed endpoint") {
    Result r = handRun(dir, ep, "k", "");
    INFO(r.output);
    CHECK(r.output.find("requires CURVE keys: start the module with --keys DIR") != std::string::npos);
    CHECK(r.output.find(did_not) != std::string::npos);
    CHECK(r.output.find("module_rc=1") != std::string::npos);
    CHECK(r.output.find("floe_rc=1") != std::string::npos);
  }
  SECTION("a keyed module on a plain endpoint") {
    Result r = handRun(dir, ep, "", "--keys other");
    INFO(r.output);
    CHECK(r.output.find("floe at " + ep) != std::string::npos);
    CHECK(r.output.find("uses no keys") != std::string::npos);  // said either way the race ends
    CHECK(r.output.find("module_rc=1") != std::string::npos);
    CHECK(r.output.find("floe_rc=1") != std::string::npos);
  }
  SECTION("the key of another module of the scene") {
    hostKeys(dir + "/stolen", dir + "/k", dir + "/k", "left", "right");
    Result r = handRun(dir, ep, "k", "--keys stolen");
    INFO(r.output);
    CHECK(r.output.find("module 'right' (floe-oscillator) was refused at HELLO: it presented the key of module "
                        "'left' (k/left.key)") != std::string::npos);
    CHECK(r.output.find("floe at " + ep + " refused this module: it presented the key of module 'left'") !=
          std::string::npos);
    CHECK(r.output.find("module_rc=1") != std::string::npos);
    CHECK(r.output.find("floe_rc=1") != std::string::npos);
  }
  CHECK(!std::filesystem::exists(dir + "/out/summary.json"));
}

TEST_CASE("plain tcp beyond loopback needs keys or insecure: true; keys need a served directory", "[curve]") {
  std::string dir = tempDir("curve-scene");
  REQUIRE(sh(bin("floe") + " keys " + dir + "/k").status == 0);
  std::string check = "cd " + dir + " && " + bin("floe") + " check " + source("configs/oscillators.yaml") +
                      " --set health.setup_timeout_s=1 ";
  std::string any = "--set modules.right.connect=tcp://0.0.0.0:" + port(3);

  Result plain = sh(check + any);
  CHECK(plain.status == 1);
  CHECK(plain.output.find("modules.right.connect: plain tcp on a non-loopback address ('tcp://0.0.0.0:" + port(3) +
                          "') is neither authenticated nor encrypted: name a key directory (keys: DIR, made by `floe "
                          "keys DIR`), or say insecure: true") != std::string::npos);
  // Accepted (then floe waits for the module, which never comes: the scene itself was valid).
  for (const std::string& ok : {any + " --set modules.right.insecure=true", any + " --set modules.right.keys=k",
                                std::string("--set modules.right.connect=tcp://127.0.0.1:") + port(3)}) {
    Result r = sh(check + ok);
    INFO(ok << "\n" << r.output);
    CHECK(r.status == 1);
    CHECK(r.output.find("module 'right' (floe-oscillator) did not connect within 1 s") != std::string::npos);
  }
  struct Bad {
    std::string set, message;
  };
  for (const Bad& b : {Bad{"--set modules.right.keys=k", "modules.right.keys: applies to a module started by hand only"},
                       Bad{any + " --set modules.right.keys=k --set modules.right.insecure=true",
                           "modules.right.insecure: contradicts keys:"},
                       Bad{any + " --set modules.right.keys=missing",
                           "modules.right.keys: 'missing' is not a directory (make one with `floe keys missing`)"},
                       Bad{any + " --set modules.right.keys=k/..", "floe.key_secret: cannot be read"}}) {
    Result r = sh(check + b.set);
    INFO(b.set << "\n" << r.output);
    CHECK(r.status == 1);
    CHECK(r.output.find(b.message) != std::string::npos);
    CHECK(r.output.find("did not connect") == std::string::npos);  // refused before any module starts
  }
}
