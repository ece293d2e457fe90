#include "slipguard/io/stop_signal.h"

#include <atomic>
#include <csignal>

namespace slipguard::io {
namespace {

std::atomic<bool> requested{false};

extern "C" void onStopSignal(int) { requested.store(true); }

}  // namespace

void installStopSignals() {
  static const bool installed = [] {
    struct sigaction a {};
    a.sa_handler = onStopSignal;
    sigemptyset(&a.sa_mask);
    sigaction(SIGINT, &a, nullptr);
    sigaction(SIGTERM, &a, nullptr);
    return true;
  }();
  (void)installed;
}

bool stopRequested() { return requested.load(); }
void setStopRequested(bool stop) { requested.store(stop); }

}  // namespace slipguard::io
