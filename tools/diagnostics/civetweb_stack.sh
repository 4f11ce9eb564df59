#!/usr/bin/env bash
# Why /metrics is not served by prometheus-cpp's Exposer in the LibTorch binaries (the finding
# in common/metrics/metrics_server.h), shown on this machine: builds the probe below (an
# Exposer on a free loopback port, fetched with curl) three ways and runs each.
#   plain        prometheus-cpp only                                   -> SERVED
#   libtorch     + Debian's LibTorch loaded (no torch call needed)     -> DID NOT START
#   tls-100k     + a 9-line library with 100 000 bytes of thread_local  -> DID NOT START
# Debian's civetweb (1.15) creates its threads with a fixed 100 KiB stack
# (pthread_attr_setstacksize(attr, 102400)); glibc puts every loaded library's static
# thread-local storage inside each new thread's stack and refuses (EINVAL) when it does not fit.
# LibTorch's dependencies bring about 106 KB of it (OpenBLAS 61 440, glog 30 457, libtorch_cpu
# 9 777, ...), so civetweb cannot create its threads ("Cannot create threads: error 0") and
# the Exposer throws "null context when constructing CivetServer".
#   tools/diagnostics/civetweb_stack.sh        (needs g++, curl, prometheus-cpp-dev, libtorch-dev)
set -euo pipefail
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prom=(-lprometheus-cpp-pull -lprometheus-cpp-core -lcivetweb-cpp -lcivetweb -lpthread)
cat > "$work/probe.cc" <<'PROBE'
// Does prometheus-cpp's civetweb Exposer serve in this process? Starts one on a free loopback
// port with a counter, fetches /metrics with curl, and prints civetweb's own log lines (its
// errors).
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
PROBE
g++ -std=c++17 -O1 -c "$work/probe.cc" -o "$work/probe.o"
echo 'thread_local char big[100000] = {1}; extern "C" char* touch() { return big; }' > "$work/tls.cc"
g++ -shared -fPIC "$work/tls.cc" -o "$work/libtlsbig.so"
g++ "$work/probe.o" -o "$work/plain" "${prom[@]}"
g++ "$work/probe.o" -o "$work/libtorch" "${prom[@]}" -Wl,--no-as-needed -ltorch -ltorch_cpu -lc10 -Wl,--as-needed
g++ "$work/probe.o" -o "$work/tls-100k" "${prom[@]}" -Wl,--no-as-needed -L"$work" -ltlsbig -Wl,--as-needed -Wl,-rpath,"$work"
for b in plain libtorch tls-100k; do
  printf '%-10s ' "$b"
  { "$work/$b" 2>&1 || true; } | tr '\n' ' '
  echo
done
