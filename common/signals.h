// Clean shutdown on SIGINT/SIGTERM: a process-wide handler (whichever thread the kernel picks,
// including threads that libraries start before main) records the signal and wakes
// WaitForTerminationSignal through a pipe. Call InstallTerminationHandler first in main.
#pragma once

namespace mpdqn {

void InstallTerminationHandler();
// Blocks until SIGINT or SIGTERM arrives; returns the signal number.
int WaitForTerminationSignal();

}  // namespace mpdqn
