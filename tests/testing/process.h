// Test support: start real project binaries as child processes on loopback ports, wait for
// the port they bound (--port_file), signal and reap them. Never leaves a child running.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

#include "absl/time/time.h"

namespace mpdqn::testing {

class ChildProcess {
 public:
  ChildProcess() = default;
  ~ChildProcess();  // SIGKILLs and reaps a still-running child
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Starts `argv[0]` with the arguments; stdout/stderr go to `log_path` (appended) if given.
  bool Start(const std::vector<std::string>& argv, const std::string& log_path = "");
  // Sends `sig`; false if not running.
  bool Signal(int sig);
  // Waits up to `timeout`; returns the exit status as waitpid reports it, or -1 on timeout.
  int Wait(absl::Duration timeout);
  bool running();
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int status_ = 0;
};

// A fresh temporary directory (removed by the caller if wanted).
std::string MakeTempDir(const std::string& prefix);
// Waits until `path` holds a port number; 0 on timeout.
int WaitForPortFile(const std::string& path, absl::Duration timeout);
// Reads a whole file ("" if missing).
std::string ReadFileOrEmpty(const std::string& path);

}  // namespace mpdqn::testing
