#include "common/signals.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>

namespace mpdqn {
namespace {

int g_pipe[2] = {-1, -1};
std::atomic<int> g_signal{0};

void OnSignal(int sig) {
  g_signal.store(sig);
  const char byte = static_cast<char>(sig);
  [[maybe_unused]] ssize_t n = write(g_pipe[1], &byte, 1);  // async-signal-safe
}

}  // namespace

void InstallTerminationHandler() {
  if (g_pipe[0] < 0 && pipe(g_pipe) == 0) {
    fcntl(g_pipe[1], F_SETFL, O_NONBLOCK);
  }
  struct sigaction sa = {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

int WaitForTerminationSignal() {
  char byte = 0;
  while (read(g_pipe[0], &byte, 1) < 0 && errno == EINTR) {
  }
  return g_signal.load();
}

}  // namespace mpdqn
