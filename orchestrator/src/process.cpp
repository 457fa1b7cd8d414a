#include "process.hpp"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

namespace floe::orch {

namespace {

std::string signalName(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  return std::to_string(sig) + (abbrev ? std::string(" (SIG") + abbrev + ")" : "");
}

}  // namespace

void Child::start(const std::string& exe, const std::vector<std::string>& args) {
  std::vector<std::string> argv_s;
  argv_s.push_back(exe);
  for (const auto& a : args) argv_s.push_back(a);
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t parent = getpid();
  pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the orchestrator died before prctl
    // Ctrl-C goes to the orchestrator, which shuts the modules down in order.
    signal(SIGINT, SIG_IGN);
    // SIGUSR1 asks floe for a checkpoint; a scheduler that signals the whole job must not
    // kill the modules with it (SIGUSR1's default action).
    signal(SIGUSR1, SIG_IGN);
    execv(exe.c_str(), argv.data());
    std::fprintf(stderr, "cannot execute %s: %s\n", exe.c_str(), std::strerror(errno));
    _exit(127);
  }
  pid_ = pid;
  reaped_ = false;
  status_.clear();
}

std::string Child::poll() {
  if (pid_ <= 0) return "";
  if (reaped_) return status_;
  int st = 0;
  pid_t r = waitpid(pid_, &st, WNOHANG | WUNTRACED);
  if (r == 0) return "";
  if (r < 0) {
    reaped_ = true;
    status_ = "disappeared";
    return status_;
  }
  if (WIFSTOPPED(st)) {
    stopped_ = true;
    return "was stopped by signal " + signalName(WSTOPSIG(st));
  }
  reaped_ = true;
  if (WIFEXITED(st)) status_ = "exited with status " + std::to_string(WEXITSTATUS(st));
  else if (WIFSIGNALED(st)) status_ = "was killed by signal " + signalName(WTERMSIG(st));
  else status_ = "ended";
  return status_;
}

void Child::terminate(double grace_s) {
  if (pid_ <= 0 || reaped_) return;
  poll();
  if (reaped_) return;
  kill(pid_, SIGTERM);
  if (stopped_) kill(pid_, SIGCONT);
  auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  while (std::chrono::steady_clock::now() < until) {
    int st;
    if (waitpid(pid_, &st, WNOHANG) == pid_) {
      reaped_ = true;
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid_, SIGKILL);
  int st;
  waitpid(pid_, &st, 0);
  reaped_ = true;
}

void Child::waitExit(double timeout_s) {
  if (pid_ <= 0 || reaped_) return;
  auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    int st;
    if (waitpid(pid_, &st, WNOHANG) == pid_) {
      reaped_ = true;
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  terminate(1.0);
}

std::string selfDirectory() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : p.parent_path().string();
}

std::string findExecutable(const std::string& name, std::string* searched) {
  namespace fs = std::filesystem;
  auto executable = [](const fs::path& p) { return access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p); };
  if (name.find('/') != std::string::npos) {
    if (searched) *searched = name;
    return executable(name) ? fs::absolute(name).string() : "";
  }
  std::vector<std::string> dirs{selfDirectory()};
  if (const char* path = std::getenv("PATH")) {
    std::string cur;
    for (const char* c = path;; ++c) {
      if (*c == ':' || *c == 0) {
        if (!cur.empty()) dirs.push_back(cur);
        cur.clear();
        if (*c == 0) break;
      } else {
        cur += *c;
      }
    }
  }
  if (searched) {
    searched->clear();
    for (std::size_t i = 0; i < dirs.size() && i < 3; ++i) *searched += (i ? ", " : "") + dirs[i];
    if (dirs.size() > 3) *searched += ", ... (PATH)";
  }
  for (const auto& d : dirs)
    if (executable(fs::path(d) / name)) return (fs::path(d) / name).string();
  return "";
}

}  // namespace floe::orch
