#pragma once
// Running the project's executables and LCM's tools from integration tests: bounded waits, and only
// the processes a test started are ever signalled (by pid).
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace botlab_test {

inline bool file_exists(const std::string& p) { return ::access(p.c_str(), F_OK) == 0; }
inline std::string shared_path(const std::string& rel) { return std::string(BOTLAB_SHARED_DIR) + "/" + rel; }
inline std::string bin_path(const std::string& tool) { return std::string(BOTLAB_BINARY_DIR) + "/bin/" + tool; }

// Runs a shell command, returns its exit status and stdout (stderr merged when merge_stderr).
struct CommandResult {
  int status = -1;
  std::string output;
};
inline CommandResult run_command(const std::string& cmd, bool merge_stderr = true) {
  CommandResult r;
  std::FILE* p = ::popen((cmd + (merge_stderr ? " 2>&1" : "")).c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// A child process started with fork/execve: the current environment plus extra "NAME=value" entries
// (which override), its stdout and stderr to output_path (/dev/null when empty). Everything the child
// needs is prepared before fork(), so the child only redirects and execs (nothing that could deadlock on
// a lock another thread held at the fork). Ended by its pid only: stop() sends SIGTERM and, after the
// grace time, SIGKILL; going out of scope while it runs does the same with a 2 s grace.
class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env = {},
                        const std::string& output_path = "") {
    std::vector<std::string> env;
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string kv = *e;
      bool overridden = false;
      for (const auto& x : extra_env) overridden |= kv.compare(0, kv.find('=') + 1, x, 0, x.find('=') + 1) == 0;
      if (!overridden) env.push_back(kv);
    }
    env.insert(env.end(), extra_env.begin(), extra_env.end());
    std::vector<char*> args, envp;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
    envp.push_back(nullptr);
    const std::string out = output_path.empty() ? "/dev/null" : output_path;
    const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (argv.empty() || fd < 0) {
      if (fd >= 0) ::close(fd);
      return;
    }
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ == 0) {
      // A test that aborts (a failed ASSERT under a sanitizer) takes its children with it (the signal
      // follows the thread that forked: start children from the test's own thread).
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::execve(args[0], args.data(), envp.data());
      ::_exit(127);
    }
    ::close(fd);
  }
  ~ChildProcess() { stop(std::chrono::milliseconds(2000)); }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // SIGTERM, then SIGKILL when it has not exited within `grace`; reaps it. Returns its exit status.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000)) {
    if (!running()) return status_;
    ::kill(pid_, SIGTERM);
    if (wait_for(grace) >= 0) return status_;
    ::kill(pid_, SIGKILL);
    int st = 0;
    ::waitpid(pid_, &st, 0);
    exited_ = true;
    status_ = 128 + SIGKILL;
    return status_;
  }
  // Whether it still runs, checked now (reaps it when it has exited).
  bool alive() { return wait_for(std::chrono::milliseconds(0)) < 0 && running(); }

  bool started() const { return pid_ > 0; }
  bool running() const { return pid_ > 0 && !exited_; }
  pid_t pid() const { return pid_; }
  // Waits up to timeout for the child to exit; returns its exit status, or -1 when it still runs.
  int wait_for(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (running()) {
      int st = 0;
      const pid_t r = ::waitpid(pid_, &st, WNOHANG);
      if (r == pid_) {
        exited_ = true;
        status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
        break;
      }
      if (std::chrono::steady_clock::now() > end) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return status_;
  }
  void signal(int sig) {
    if (running()) ::kill(pid_, sig);
  }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = -1;
};

// Waits until the file at `path` (a child's output, see ChildProcess) contains `needle`: the line a live
// program prints once it has subscribed, so a test publishes only after that event. False on timeout, or
// at once when `child` has exited without printing it.
inline bool wait_for_output(ChildProcess& child, const std::string& path, const std::string& needle,
                            std::chrono::milliseconds timeout = std::chrono::milliseconds(20000)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    if (text.str().find(needle) != std::string::npos) return true;
    if (!child.alive()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

}  // namespace botlab_test
