#include "app/StopSignal.hpp"

#include <signal.h>

namespace fracviz {

volatile std::sig_atomic_t stopSignal = 0;

namespace {
extern "C" void recordStop(int signal) { stopSignal = signal; }
}  // namespace

void installStopHandlers() {
  struct sigaction action {};
  action.sa_handler = recordStop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART | SA_RESETHAND;  // writes are not interrupted; a second signal is fatal
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int exitCodeFor(int signal) { return 128 + signal; }

const char* signalName(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "a signal";
  }
}

}  // namespace fracviz
