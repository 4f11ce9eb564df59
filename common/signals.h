// Clean shutdown on SIGINT/SIGTERM: block the signals in every thread (call first thing in
// main, before any thread starts), then wait for one in the main thread.
#pragma once

namespace mpdqn {

void BlockTerminationSignals();
// Blocks until SIGINT or SIGTERM arrives; returns the signal number.
int WaitForTerminationSignal();

}  // namespace mpdqn
