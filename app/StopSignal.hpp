#pragma once
// SIGINT, SIGTERM and SIGHUP stop a run cleanly. The handlers only record the signal; the run loop
// (Run.cpp) checks it between steps, closes every file and marks the run incomplete, and the
// command line exits with 128 + the first signal (130 for SIGINT, 143 for SIGTERM, 129 for SIGHUP).
// Further signals while it stops change nothing: the files are completed whatever arrives (a
// `timeout` or a closing terminal sends several), and only SIGKILL ends fracviz at once.
#include <csignal>

namespace fracviz {

// The first stop signal received, 0 while none was.
extern volatile std::sig_atomic_t stopSignal;

void installStopHandlers();

// SIGPIPE ignored: a reader of stdout that goes away (`fracviz scene.json | head`) makes the
// writes to stdout fail, which the command line reports at its end, instead of killing fracviz in
// the middle of a file.
void ignoreBrokenPipe();

int exitCodeFor(int signal);         // 128 + signal
const char* signalName(int signal);  // "SIGINT", "SIGTERM", "SIGHUP"

}  // namespace fracviz
