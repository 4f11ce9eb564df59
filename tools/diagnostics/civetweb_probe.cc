// Does prometheus-cpp's civetweb Exposer serve in this process? Starts one on a free loopback
// port with a counter, fetches /metrics with curl, and prints civetweb's own log lines (its
// errors). tools/diagnostics/civetweb_stack.sh builds it against different libraries.
#include <CivetServer.h>
#include <civetweb.h>
#include <prometheus/counter.h>
#include <prometheus/exposer.h>
#include <prometheus/registry.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <string>

namespace {
int LogMessage(const struct mg_connection* /*connection*/, const char* message) {
  std::fprintf(stderr, "civetweb: %s\n", message);
  return 1;
}
}  // namespace

int main() {
  CivetCallbacks callbacks;
  std::memset(&callbacks, 0, sizeof callbacks);
  callbacks.log_message = LogMessage;
  try {
    prometheus::Exposer exposer{"127.0.0.1:0", 2, &callbacks};
    auto registry = std::make_shared<prometheus::Registry>();
    prometheus::BuildCounter().Name("probe_total").Help("probe").Register(*registry).Add({}).Increment(3);
    exposer.RegisterCollectable(registry);
    const int port = exposer.GetListeningPorts().at(0);
    const std::string fetch = "curl -s -m 5 http://127.0.0.1:" + std::to_string(port) +
                              "/metrics | grep -q '^probe_total 3'";
    const bool served = std::system(fetch.c_str()) == 0;
    std::printf("%s\n", served ? "SERVED" : "NOT SERVED (started, but no answer)");
    return served ? 0 : 1;
  } catch (const std::exception& e) {
    std::printf("DID NOT START: %s\n", e.what());
    return 1;
  }
}
