#include "app/StopSignal.hpp"

#include <signal.h>

#include <initializer_list>

namespace fracviz {

volatile std::sig_atomic_t stopSignal = 0;

namespace {
// The first signal names the stop (its exit code); the handler stays installed, so a second one
// cannot end the process before the files are complete.
extern "C" void recordStop(int signal) {
  if (stopSignal == 0) stopSignal = signal;
}
}  // namespace

void installStopHandlers() {
  struct sigaction action {};
  action.sa_handler = recordStop;
  sigemptyset(&action.sa_mask);
  // Block the other stop signals while the handler runs, so that two arriving together cannot
  // both see stopSignal == 0.
  for (const int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&action.sa_mask, s);
  action.sa_flags = SA_RESTART;  // writes are not interrupted
  for (const int s : {SIGINT, SIGTERM, SIGHUP}) sigaction(s, &action, nullptr);
}

void ignoreBrokenPipe() {
  struct sigaction action {};
  action.sa_handler = SIG_IGN;
  sigemptyset(&action.sa_mask);
  sigaction(SIGPIPE, &action, nullptr);
}

int exitCodeFor(int signal) { return 128 + signal; }

const char* signalName(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "a signal";
  }
}

}  // namespace fracviz
