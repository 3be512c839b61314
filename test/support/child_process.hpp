// A service process started by an integration test: SIGTERM and wait on stop(), SIGKILL if
// the test ends first.
#pragma once

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

extern char** environ;

namespace mc::testing {

class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& argv) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    if (posix_spawn(&pid_, args[0], nullptr, nullptr, args.data(), environ) != 0) pid_ = -1;
  }
  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  // Sends `signal`, waits, and returns the exit code (128 + signal when killed by one).
  int stop(int signal = SIGTERM) {
    if (pid_ <= 0) return -1;
    kill(pid_, signal);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  ~ChildProcess() {
    if (pid_ > 0) kill(pid_, SIGKILL), waitpid(pid_, nullptr, 0);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

 private:
  pid_t pid_ = -1;
};

// lcm-logger recording `url` into `log`, ahead of the services in the CPU as mc up --record runs
// it (scripts/lib/launch.py: with LCM's 30 queued messages per subscription, a logger starved on
// 2 cores by a lockstep run loses states). Real-time priority where the machine allows it, else
// nice -10 (root), else as it is.
inline std::vector<std::string> lcm_logger_command(const std::string& url, const std::string& log) {
  static const bool fifo = std::system("chrt -f 10 true >/dev/null 2>&1") == 0;
  static const bool nice = !fifo && std::system("nice -n -10 true >/dev/null 2>&1") == 0 && geteuid() == 0;
  std::vector<std::string> cmd;
  if (fifo) cmd = {"/usr/bin/chrt", "-f", "10"};
  if (nice) cmd = {"/usr/bin/nice", "-n", "-10"};
  for (const std::string& a : {std::string("/usr/bin/lcm-logger"), std::string("--quiet"), "--lcm-url=" + url, log})
    cmd.push_back(a);
  return cmd;
}

}  // namespace mc::testing
