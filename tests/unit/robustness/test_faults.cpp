// Faults during a run (issue 17, docs/robustness.md section 6), as a user meets them:
//  - health.retries: a module killed (SIGKILL) or stopped (SIGSTOP) during a run is survived:
//    every module is started again from the last complete checkpoint and the finished results.h5
//    and field files are those of an uninterrupted run; a failure that repeats at the same step
//    after a restore stops the run;
//  - SIGUSR1 to floe writes a checkpoint and the run goes on;
//  - results.h5 and the field files are read (C++ HDF5, h5py) while floe writes them;
//    plot_ice_load.py --watch;
//  - a file-size limit (ulimit -f) stops the run naming the file, and --restart recovers bitwise;
//  - a second run into the output directory of a running one is refused.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "helpers.hpp"

using namespace floe::test;

namespace {

// The oscillators scene (two floe-oscillator modules), `extra` appended to the command line.
std::string oscillators(const std::string& out, const std::string& extra) {
  return bin("floe") + " run " + source("configs/oscillators.yaml") + " --out " + out + " --quiet " + extra;
}

int count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (auto p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) ++n;
  return n;
}

// results.h5 byte for byte, every field file with h5diff, every XDMF file byte for byte.
void requireSameOutputs(const std::string& run, const std::string& ref) {
  CHECK(readFile(run + "/results.h5") == readFile(ref + "/results.h5"));
  REQUIRE(sh("command -v h5diff").status == 0);  // hdf5-tools (scripts/install-deps.sh)
  for (const char* m : {"left", "right"}) {
    INFO(m);
    REQUIRE(std::filesystem::exists(run + "/" + m + "_fields.h5"));
    Result d = sh("h5diff " + run + "/" + m + "_fields.h5 " + ref + "/" + m + "_fields.h5");
    INFO(d.output);
    CHECK(d.status == 0);
    CHECK(readFile(run + "/" + m + ".xdmf") == readFile(ref + "/" + m + ".xdmf"));
  }
}

// Shell: after the N-th restart (floe's log, LOG) wait for the next checkpoint of DIR
// (checkpoints/latest replaced) while floe ($FP) runs.
std::string afterRestart(const std::string& dir, const std::string& log, int n) {
  const std::string latest = dir + "/checkpoints/latest";
  std::string s = "while [ $(grep -c 'floe: restarted from' " + log + ") -lt ";
  s += std::to_string(n);
  return s + " ] && kill -0 $FP 2>/dev/null; do sleep 0.02; done; L=$(cat " + latest + " 2>/dev/null); "
         "while { [ ! -f " + latest + " ] || [ \"$(cat " + latest + ")\" = \"$L\" ]; } && kill -0 $FP 2>/dev/null; "
         "do sleep 0.02; done; sleep 0.2; ";
}

}  // namespace

TEST_CASE("health.retries: modules killed twice and stopped once are survived, results bitwise", "[faults]") {
  std::string dir = tempDir("retries");
  const std::string steps = "--set time.steps=12000 --set output.fields=1000";
  Result ref = sh(oscillators(dir + "/ref", steps));
  REQUIRE(ref.status == 0);

  // A module of floe ($FP) is picked by its name among floe's children (pkill -P).
  const std::string run = dir + "/run";
  const std::string log = dir + "/run.log";
  std::string cmd = "(";
  cmd += oscillators(run, steps + " --checkpoint-every 1000 --set health.retries=3");
  Result r = sh(cmd + " > " + log + " 2>&1 & FP=$!; " + afterRestart(run, log, 0) +
                "pkill -KILL -P $FP -f 'name righ[t]'; " +
                afterRestart(run, log, 1) + "pkill -KILL -P $FP -f 'name lef[t]'; " + afterRestart(run, log, 2) +
                "pkill -STOP -P $FP -f 'name righ[t]'; wait $FP; echo rc=$?; cat " + log + ") 2>&1");
  INFO(r.output);
  REQUIRE(r.output.find("rc=0") != std::string::npos);
  CHECK(r.output.find("retry 1 of 3 (health.retries): module 'right'") != std::string::npos);
  CHECK(r.output.find("was killed by signal 9 (SIGKILL) at step") != std::string::npos);
  CHECK(r.output.find("retry 2 of 3 (health.retries): module 'left'") != std::string::npos);
  CHECK(r.output.find("retry 3 of 3 (health.retries): module 'right'") != std::string::npos);
  CHECK(r.output.find("was stopped by signal 19 (SIGSTOP) at step") != std::string::npos);
  CHECK(count(r.output, "floe: restarted from " + run + "/checkpoints/step_") == 3);
  std::string summary = readFile(run + "/summary.json");
  CHECK(jsonNumber(summary, "retries") == 3);
  CHECK(jsonNumber(summary, "steps") == 12000);
  // As many checkpoints are left as by an uninterrupted run: the last two.
  int checkpoints = 0;
  for (const auto& e : std::filesystem::directory_iterator(run + "/checkpoints"))
    checkpoints += e.path().filename().string().rfind("step_", 0) == 0;
  CHECK(checkpoints == 2);
  requireSameOutputs(run, dir + "/ref");
  CHECK(jsonNumber(readFile(dir + "/ref/summary.json"), "retries") == 0);
}

TEST_CASE("health.retries: the PD module of the cracking plate killed twice, results bitwise", "[faults][pd]") {
  std::string dir = tempDir("retries-pd");
  auto plate = [&](const std::string& out, const std::string& extra) {
    return bin("floe") + " run " + source("configs/plate_crack_pd.yaml") + " --out " + out +
           " --quiet --set time.steps=1200 --set output.fields=200 --set modules.pd.threads=1 " + extra;
  };
  REQUIRE(sh(plate(dir + "/ref", "")).status == 0);
  const std::string run = dir + "/run", log = dir + "/run.log";
  std::string cmd = "(";
  cmd += plate(run, "--checkpoint-every 200 --set health.retries=3");
  Result r = sh(cmd + " > " + log + " 2>&1 & FP=$!; " + afterRestart(run, log, 0) +
                "pkill -KILL -P $FP -f 'name p[d]'; " + afterRestart(run, log, 1) +
                "pkill -KILL -P $FP -f 'name p[d]'; wait $FP; echo rc=$?; cat " + log + ") 2>&1");
  INFO(r.output);
  REQUIRE(r.output.find("rc=0") != std::string::npos);
  CHECK(count(r.output, "(health.retries): module 'pd' (floe-pd, pid ") == 2);
  CHECK(count(r.output, "was killed by signal 9 (SIGKILL) at step") == 2);
  CHECK(jsonNumber(readFile(run + "/summary.json"), "retries") == 2);
  CHECK(readFile(run + "/results.h5") == readFile(dir + "/ref/results.h5"));
  Result d = sh("h5diff " + run + "/pd_fields.h5 " + dir + "/ref/pd_fields.h5");
  INFO(d.output);
  CHECK(d.status == 0);
  CHECK(readFile(run + "/pd.xdmf") == readFile(dir + "/ref/pd.xdmf"));
}

TEST_CASE("health.retries: retries used up, or a failure that repeats at the same step, stop the run", "[faults]") {
  std::string dir = tempDir("retries-stop");
  // A deterministic crash: `right` aborts in step 1234 every time it gets there.
  Result det = sh(oscillators(dir + "/det", "--set time.steps=3000 --checkpoint-every 500 --set health.retries=3 "
                                            "--set modules.right.abort_at_step=1234"));
  INFO(det.output);
  CHECK(det.status == 1);
  CHECK(count(det.output, "floe: retry ") == 1);
  CHECK(det.output.find("retry 1 of 3 (health.retries): module 'right'") != std::string::npos);
  CHECK(det.output.find("restarting every module from " + dir + "/det/checkpoints/step_1000") != std::string::npos);
  CHECK(det.output.find("was killed by signal 6 (SIGABRT) at step 1234 (t = ") != std::string::npos);
  CHECK(det.output.find("again at the same step as before the restore: a failure that repeats after a restore is "
                        "not retried") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir + "/det/summary.json"));

  // A hang (no answer within health.timeout_s) is retried the same way, and stops the same way.
  Result hang = sh(oscillators(dir + "/hang", "--set time.steps=3000 --checkpoint-every 500 --set health.retries=3 "
                                              "--set health.timeout_s=1 --set modules.left.hang_at_step=777"));
  INFO(hang.output);
  CHECK(hang.status == 1);
  CHECK(count(hang.output, "floe: retry ") == 1);
  CHECK(hang.output.find("retry 1 of 3 (health.retries): module 'left'") != std::string::npos);
  CHECK(hang.output.find("did not answer within 1 s (health.timeout_s) at step 777 (") != std::string::npos);
  CHECK(hang.output.find("restarting every module from " + dir + "/hang/checkpoints/step_500") != std::string::npos);
  CHECK(hang.output.find("again at the same step as before the restore") != std::string::npos);

  // Before the first checkpoint, a retry starts the run again from step 0; with health.retries
  // used up the next failure ends the run, naming the limit.
  Result early = sh(oscillators(dir + "/early", "--set time.steps=3000 --set health.retries=1 "
                                                "--set modules.left.abort_at_step=100"));
  INFO(early.output);
  CHECK(early.status == 1);
  CHECK(early.output.find("retry 1 of 1 (health.retries): module 'left'") != std::string::npos);
  CHECK(early.output.find("restarting every module from step 0 (no checkpoint yet)") != std::string::npos);
  CHECK(early.output.find("health.retries = 1 used up: not retried again") != std::string::npos);

  // Without health.retries a failure ends the run as before, and --record refuses retries.
  Result none = sh(oscillators(dir + "/none", "--set time.steps=3000 --set modules.left.abort_at_step=100"));
  CHECK(none.status == 1);
  CHECK(none.output.find("floe: retry") == std::string::npos);
  Result rec = sh(oscillators(dir + "/rec", "--set time.steps=30 --record --set health.retries=2"));
  CHECK(rec.status == 1);
  CHECK(rec.output.find("health.retries: retries cannot be combined with --record") != std::string::npos);
}

TEST_CASE("SIGUSR1 to floe writes a checkpoint at the next step and the run goes on", "[faults]") {
  std::string dir = tempDir("usr1");
  const std::string steps = "--set time.steps=8000 --set output.fields=1000";
  Result ref = sh(oscillators(dir + "/ref", steps));
  REQUIRE(ref.status == 0);
  // No --checkpoint-every. SIGUSR1 goes to floe and to its modules too (as a scheduler that
  // signals the whole job does): the modules ignore it.
  const std::string run = dir + "/run";
  std::string cmd = "(";
  cmd += oscillators(run, steps);
  cmd += " & FP=$!; while [ ! -f " + run + "/results.h5 ] && kill -0 $FP; do sleep 0.02; done; sleep 1; ";
  cmd += "pkill -USR1 -P $FP; kill -USR1 $FP; wait $FP; echo rc=$?) 2>&1";
  Result r = sh(cmd);
  INFO(r.output);
  REQUIRE(r.output.find("rc=0") != std::string::npos);
  CHECK(count(r.output, "floe: SIGUSR1: checkpoint of step ") == 1);
  REQUIRE(std::filesystem::exists(run + "/checkpoints/latest"));
  std::string latest = readFile(run + "/checkpoints/latest");
  const std::string name = latest.substr(0, latest.size() - 1);
  CHECK(r.output.find("written to " + run + "/checkpoints/" + name) != std::string::npos);
  CHECK(readFile(run + "/results.h5") == readFile(dir + "/ref/results.h5"));
  // The checkpoint is a complete one: the run restarted from it ends bitwise the same.
  Result again = sh(bin("floe") + " run --restart " + run + " --quiet");
  INFO(again.output);
  REQUIRE(again.status == 0);
  CHECK(again.output.find("restarted from " + run + "/checkpoints/step_") != std::string::npos);
  requireSameOutputs(run, dir + "/ref");
}

namespace {

// Waits up to `seconds` for `path` to exist.
bool waitFor(const std::string& path, double seconds) {
  for (int i = 0; i < seconds * 20; ++i) {
    if (std::filesystem::exists(path)) return true;
    sh("sleep 0.05");
  }
  return std::filesystem::exists(path);
}

}  // namespace

TEST_CASE("results.h5 is read while floe writes it, and plot_ice_load.py --watch redraws until the end", "[faults]") {
  std::string dir = tempDir("watch");
  const std::string out = dir + "/run";
  // The small ship scene, 12000 steps (~15 s here): hull forces for the plot, a field output
  // (and so a flush of results.h5) every 1000 steps.
  sh("((" + bin("floe") + " run " + source("configs/ship_ice_small.yaml") + " --out " + out +
     " --quiet --set time.steps=12000 --set output.fields=1000 > " + dir + "/floe.log 2>&1; echo $? > " + dir +
     "/floe.rc) > /dev/null 2>&1 &)");
  REQUIRE(waitFor(out + "/results.h5", 120));
  sh("((env -u HDF5_USE_FILE_LOCKING /usr/bin/python3 " + source("tools/plot_ice_load.py") + " " + out +
     " --watch 1 > " + dir + "/watch.log 2>&1; echo $? > " + dir + "/watch.rc) > /dev/null 2>&1 &)");
  // A C++ reader (plain H5Fopen, read-only) and h5py with default flags, while floe runs.
  std::vector<double> t = readDataset(out + "/results.h5", "/time");
  CHECK(!t.empty());
  Result py = sh("env -u HDF5_USE_FILE_LOCKING /usr/bin/python3 -c \"import h5py; f = h5py.File('" + out +
                 "/results.h5', 'r'); print('rows', len(f['time']), len(f['hull/ice_force_x_N']))\"");
  INFO(py.output);
  CHECK(py.status == 0);
  CHECK(py.output.find("rows ") != std::string::npos);
  // The field files too, as ParaView reads them: every dataset the XDMF names is in the HDF5
  // file (which the modules close between outputs; tried again if opened during one).
  const std::string fields_check =
      "import h5py, re, sys, time\n"
      "for attempt in range(20):\n"
      "    try:\n"
      "        for m in ('pd', 'hull'):\n"
      "            x = open('" + out + "/' + m + '.xdmf').read()\n"
      "            names = re.findall(r'_fields.h5:(/[^<]+)<', x)\n"
      "            with h5py.File('" + out + "/' + m + '_fields.h5', 'r') as f:\n"
      "                n = sum(f[p].size > 0 for p in names)\n"
      "            print(m, 'datasets', n, 'of', len(names))\n"
      "            assert n == len(names) and n > 0\n"
      "        sys.exit(0)\n"
      "    except (OSError, KeyError) as e:\n"
      "        print('retry:', e); time.sleep(0.2)\n"
      "sys.exit(1)\n";
  writeFile(dir + "/fields_check.py", fields_check);
  Result fields = sh("env -u HDF5_USE_FILE_LOCKING /usr/bin/python3 " + dir + "/fields_check.py");
  INFO(fields.output);
  CHECK(fields.status == 0);
  CHECK_FALSE(std::filesystem::exists(out + "/summary.json"));  // still running: read mid-run
  CHECK(std::filesystem::exists(out + "/results.h5.part"));

  REQUIRE(waitFor(dir + "/floe.rc", 240));
  INFO(readFile(dir + "/floe.log"));
  CHECK(readFile(dir + "/floe.rc") == "0\n");
  REQUIRE(waitFor(dir + "/watch.rc", 60));
  std::string watch = readFile(dir + "/watch.log");
  INFO(watch);
  CHECK(readFile(dir + "/watch.rc") == "0\n");
  CHECK(count(watch, "ice_load.png\n") >= 3);  // redrawn while running, and the final one
  CHECK(std::filesystem::exists(out + "/ice_load.png"));
  CHECK_FALSE(std::filesystem::exists(out + "/results.h5.part"));
  CHECK(readDataset(out + "/results.h5", "/time").size() == 1201);  // every row (interval 10, and step 0)
}

TEST_CASE("a second run into the directory of a running one is refused and leaves it intact", "[faults]") {
  std::string dir = tempDir("lock");
  const std::string steps = "--set time.steps=12000 --set output.fields=500 --checkpoint-every 3000";
  REQUIRE(sh(oscillators(dir + "/ref", steps)).status == 0);
  const std::string run = dir + "/run";
  sh("((" + oscillators(run, steps) + " > " + dir + "/floe.log 2>&1; echo $? > " + dir +
     "/floe.rc) > /dev/null 2>&1 &)");
  REQUIRE(waitFor(run + "/checkpoints/latest", 120));  // writing its files
  const std::string refused = "floe: error: the output directory " + run + " is in use by another floe run";
  for (const std::string& second : {oscillators(run, steps), bin("floe") + " run --restart " + run + " --quiet"}) {
    Result r = sh(second);
    INFO(second << "\n" << r.output);
    CHECK(r.status == 1);
    CHECK(r.output.find(refused) != std::string::npos);
  }
  REQUIRE(waitFor(dir + "/floe.rc", 240));
  INFO(readFile(dir + "/floe.log"));
  CHECK(readFile(dir + "/floe.rc") == "0\n");
  requireSameOutputs(run, dir + "/ref");
  // Once it has ended, the directory is free again.
  CHECK(sh(bin("floe") + " run --restart " + run + " --quiet").status == 0);
}

namespace {

// Every file under `dir` whose name ends with `suffix`.
std::vector<std::string> filesEnding(const std::string& dir, const std::string& suffix) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    std::string p = e.path().string();
    if (p.size() >= suffix.size() && p.compare(p.size() - suffix.size(), suffix.size(), suffix) == 0) out.push_back(p);
  }
  return out;
}

}  // namespace

TEST_CASE("a file-size limit stops the run naming the file; the last checkpoint restarts it bitwise", "[faults]") {
  std::string dir = tempDir("fsize");
  SECTION("results.h5 reaches the limit") {
    const std::string steps = "--set time.steps=20000 --set output.fields=1000";
    REQUIRE(sh(oscillators(dir + "/ref", steps)).status == 0);
    const std::string run = dir + "/run";
    // ulimit -f 600: 300 KiB in /bin/sh (dash: 512-byte blocks), 600 KiB in bash; floe and
    // the modules ignore SIGXFSZ, so the write fails with EFBIG.
    Result r = sh("(ulimit -f 600; " + oscillators(run, steps + " --checkpoint-every 1000") + ")");
    INFO(r.output);
    CHECK(r.status == 1);
    CHECK(r.output.find("floe: error: cannot write " + run + "/results.h5.part: ") != std::string::npos);
    CHECK(r.output.find("(File too large); the disk is full or a file-size limit was hit") != std::string::npos);
    CHECK(r.output.find("HDF5-DIAG") == std::string::npos);  // one message, not HDF5's stack
    CHECK_FALSE(std::filesystem::exists(run + "/summary.json"));
    CHECK_FALSE(std::filesystem::exists(run + "/results.h5.part"));
    CHECK(filesEnding(run, ".tmp").empty());
    // results.h5 is the complete copy of an earlier flush.
    std::vector<double> t = readDataset(run + "/results.h5", "/time");
    CHECK(!t.empty());
    CHECK(t.size() < 20001);
    std::string latest = readFile(run + "/checkpoints/latest");
    REQUIRE(!latest.empty());
    CHECK(std::filesystem::exists(run + "/checkpoints/" + latest.substr(0, latest.size() - 1) + "/orchestrator.h5"));
    // Space back (no limit): --restart ends bitwise as the uninterrupted run.
    Result again = sh(bin("floe") + " run --restart " + run + " --quiet");
    INFO(again.output);
    REQUIRE(again.status == 0);
    requireSameOutputs(run, dir + "/ref");
  }
  SECTION("a module's field file reaches the limit, at any size") {
    const std::string steps = "--set time.steps=8000 --set output.fields=10 --set output.interval=100";
    REQUIRE(sh(oscillators(dir + "/ref", steps)).status == 0);
    // Limits (dash's 512-byte blocks) that stop the run after its first checkpoint, in outputs
    // 150 to 576 of the 801: each output's space is reserved before it is written, so the
    // file is never damaged and the restart needs no repair.
    for (int limit : {1000, 2200, 3000}) {
      const std::string run = dir + "/run_" + std::to_string(limit);
      INFO("ulimit -f " << limit);
      Result r = sh("(ulimit -f " + std::to_string(limit) + "; " + oscillators(run, steps + " --checkpoint-every 1000") +
                    ")");
      INFO(r.output);
      CHECK(r.status == 1);
      CHECK(r.output.find("failed at step") != std::string::npos);
      CHECK(r.output.find(": cannot write " + run + "/") != std::string::npos);
      CHECK(r.output.find("_fields.h5: cannot reserve ") != std::string::npos);
      CHECK(r.output.find("the file is left as its last output left it (File too large); the disk is full or a "
                          "file-size limit was hit") != std::string::npos);
      CHECK(r.output.find("HDF5-DIAG") == std::string::npos);
      CHECK_FALSE(std::filesystem::exists(run + "/summary.json"));
      CHECK(readFile(run + "/left.xdmf").find("</Xdmf>") != std::string::npos);  // the XDMF is whole
      CHECK(filesEnding(run, ".writing").empty());                                   // no output half-written
      Result again = sh(bin("floe") + " run --restart " + run + " --quiet");
      INFO(again.output);
      REQUIRE(again.status == 0);
      CHECK(again.output.find("was left incomplete") == std::string::npos);
      requireSameOutputs(run, dir + "/ref");
    }
    // A field file that a stop during an output left marked (.writing) is repaired from the
    // checkpoint: its checkpointed outputs are copied into a new file.
    const std::string run = dir + "/run_marked";
    REQUIRE(sh("(ulimit -f 1700; " + oscillators(run, steps + " --checkpoint-every 1000") + ")").status == 1);
    writeFile(run + "/left_fields.h5.writing", "");
    Result again = sh(bin("floe") + " run --restart " + run + " --quiet");
    INFO(again.output);
    REQUIRE(again.status == 0);
    CHECK(again.output.find(run + "/left_fields.h5 was left incomplete (a failed write, or the run stopped during an "
                            "output); its ") != std::string::npos);
    requireSameOutputs(run, dir + "/ref");
  }
}
