#pragma once
// Child processes for the viewer's integration tests: started with posix_spawn so the test knows each
// pid, and ended by that pid only.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace botlab::test {

// Starts argv[0] (a path) with the current environment plus extra "NAME=value" entries; output to log_path.
inline pid_t spawn_process(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env,
                           const std::string& log_path) {
  std::vector<std::string> env_strings;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string s = *e;
    bool overridden = false;
    for (const auto& x : extra_env) overridden |= s.substr(0, s.find('=') + 1) == x.substr(0, x.find('=') + 1);
    if (!overridden) env_strings.push_back(s);
  }
  env_strings.insert(env_strings.end(), extra_env.begin(), extra_env.end());
  std::vector<char*> args, env;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  for (const auto& e : env_strings) env.push_back(const_cast<char*>(e.c_str()));
  env.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  if (posix_spawn(&pid, args[0], &fa, nullptr, args.data(), env.data()) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

inline bool process_running(pid_t pid) {
  int status = 0;
  return pid > 0 && waitpid(pid, &status, WNOHANG) == 0;
}

// SIGTERM, then SIGKILL after timeout; reaps the child.
inline void stop_process(pid_t pid, std::chrono::milliseconds timeout = std::chrono::milliseconds(3000)) {
  if (pid <= 0) return;
  kill(pid, SIGTERM);
  const auto until = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (std::chrono::steady_clock::now() < until) {
    if (waitpid(pid, &status, WNOHANG) != 0) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
}

// Stops a child when the test ends, however it ends.
struct ProcessGuard {
  pid_t pid = -1;
  ~ProcessGuard() { stop_process(pid); }
};

}  // namespace botlab::test
