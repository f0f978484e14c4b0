#pragma once
// Running the project's executables and LCM's tools from integration tests: bounded waits, and only
// the processes a test started are ever signalled (by pid).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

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

// A child process started with fork/execve with extra environment variables; killed (SIGKILL, by its
// pid) and reaped when the object goes out of scope while it still runs.
class ChildProcess {
 public:
  ChildProcess(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env) {
    pid_ = ::fork();
    if (pid_ == 0) {
      for (const auto& e : extra_env) ::putenv(const_cast<char*>(e.c_str()));
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      // Quiet children: their output is not the test's.
      std::FILE* devnull = std::fopen("/dev/null", "w");
      if (devnull != nullptr) {
        ::dup2(fileno(devnull), 1);
        ::dup2(fileno(devnull), 2);
      }
      ::execv(args[0], args.data());
      ::_exit(127);
    }
  }
  ~ChildProcess() {
    if (running()) {
      ::kill(pid_, SIGKILL);
      int st;
      ::waitpid(pid_, &st, 0);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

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

}  // namespace botlab_test
