#ifndef MRSLAM_TESTS_SUPPORT_CHILD_PROCESS_H_
#define MRSLAM_TESTS_SUPPORT_CHILD_PROCESS_H_

// A process started by a test and killed by PID when the test ends, pass or fail: the
// destructor sends SIGKILL (if still running) and reaps it, so no test leaves a process
// behind even when an assertion returns early.

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace mrslam::testing {

class ChildProcess {
 public:
  // Starts `argv[0]` with the arguments; stdout and stderr go to `log_path` if given.
  explicit ChildProcess(const std::vector<std::string>& argv, const std::string& log_path = "") {
    pid_ = fork();
    if (pid_ == 0) {
      if (!log_path.empty()) {
        FILE* log = std::fopen(log_path.c_str(), "w");
        if (log != nullptr) {
          dup2(fileno(log), STDOUT_FILENO);
          dup2(fileno(log), STDERR_FILENO);
        }
      }
      std::vector<char*> args;
      for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execv(args[0], args.data());
      std::perror("execv");
      _exit(127);
    }
  }
  ~ChildProcess() { Kill(); }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool started() const { return pid_ > 0; }

  void Signal(int sig) {
    if (running()) ::kill(pid_, sig);
  }

  // SIGKILL and reap. Idempotent.
  void Kill() {
    if (pid_ > 0 && !exit_status_) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      waitpid(pid_, &status, 0);
      exit_status_ = status;
    }
  }

  bool running() {
    if (pid_ <= 0 || exit_status_) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      exit_status_ = status;
      return false;
    }
    return true;
  }

  // Waits up to `timeout` for the process to exit; returns its exit code, or nullopt if it
  // is still running or died from a signal.
  std::optional<int> Wait(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (running() && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (!exit_status_ || !WIFEXITED(*exit_status_)) return std::nullopt;
    return WEXITSTATUS(*exit_status_);
  }

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_status_;
};

}  // namespace mrslam::testing

#endif  // MRSLAM_TESTS_SUPPORT_CHILD_PROCESS_H_
