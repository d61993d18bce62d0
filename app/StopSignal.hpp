#pragma once
// SIGINT and SIGTERM stop a run cleanly. The handlers only record the signal; the run loop
// (Run.cpp) checks it between steps, closes every file and marks the run incomplete, and the
// command line exits with 128 + the signal (130 for SIGINT, 143 for SIGTERM). A second signal of
// the same kind ends the process at once (the default action).
#include <csignal>

namespace fracviz {

// The signal received, 0 while none was.
extern volatile std::sig_atomic_t stopSignal;

void installStopHandlers();

int exitCodeFor(int signal);         // 128 + signal
const char* signalName(int signal);  // "SIGINT", "SIGTERM"

}  // namespace fracviz
