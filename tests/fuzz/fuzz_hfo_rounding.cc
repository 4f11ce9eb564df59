// The HFO client's text transport: every double the simulated server sends is rounded as
// rcssserver's 6-significant-digit text and librcsc's strtod would round it. RoundTo6Digits
// (a fast path) must equal printf("%.6g") + strtod bit for bit for every finite double, and
// leave NaN and Inf as they are.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "env_server/domains/hfo/hfo_client.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  for (size_t at = 0; at + 8 <= size && at < 8 * 64; at += 8) {
    double x;
    std::memcpy(&x, data + at, 8);
    const double got = mpdqn::domains::hfo::RoundTo6Digits(x);
    if (!std::isfinite(x)) {
      if (!(std::isnan(x) ? std::isnan(got) : got == x)) std::abort();
      continue;
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    const double want = std::strtod(buf, nullptr);
    if (std::memcmp(&got, &want, 8) != 0) {
      std::fprintf(stderr, "RoundTo6Digits(%.17g) = %.17g, printf/strtod give %.17g\n", x, got, want);
      std::abort();
    }
  }
  return 0;
}
