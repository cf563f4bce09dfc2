#include "services/common/shutdown_signal.h"

#include <pthread.h>
#include <signal.h>

namespace mrslam {
namespace {

sigset_t ShutdownSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR1);  // internal: wakes the waiter when the service ends by itself
  return set;
}

}  // namespace

ShutdownSignal::ShutdownSignal(std::function<void(int)> on_signal) {
  sigset_t set = ShutdownSignals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  waiter_ = std::thread([this, set, on_signal = std::move(on_signal)] {
    int sig = 0;
    if (sigwait(&set, &sig) != 0) return;
    if (sig == SIGUSR1) return;
    received_ = sig;
    on_signal(sig);
  });
}

ShutdownSignal::~ShutdownSignal() {
  if (received_ == 0) pthread_kill(waiter_.native_handle(), SIGUSR1);
  waiter_.join();
}

}  // namespace mrslam
