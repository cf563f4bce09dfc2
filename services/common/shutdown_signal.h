#ifndef MRSLAM_SERVICES_COMMON_SHUTDOWN_SIGNAL_H_
#define MRSLAM_SERVICES_COMMON_SHUTDOWN_SIGNAL_H_

#include <atomic>
#include <functional>
#include <thread>

namespace mrslam {

// Turns SIGINT and SIGTERM into a call of `on_signal` on a thread of its own (never in a
// signal handler), so a service can stop its reactor and save its state cleanly.
// Construct it in main before any other thread starts: it blocks the two signals in the
// calling thread, and threads started afterwards inherit the mask.
class ShutdownSignal {
 public:
  explicit ShutdownSignal(std::function<void(int signal)> on_signal);
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  int received() const { return received_.load(); }

 private:
  std::atomic<int> received_{0};
  std::thread waiter_;
};

}  // namespace mrslam

#endif  // MRSLAM_SERVICES_COMMON_SHUTDOWN_SIGNAL_H_
