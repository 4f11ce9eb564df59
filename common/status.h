// Status helpers: the macros that Debian's abseil (20220623) does not ship, and CHECKs for
// programmer errors. World errors are absl::Status; broken invariants abort via MPDQN_CHECK.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define MPDQN_CONCAT_INNER(a, b) a##b
#define MPDQN_CONCAT(a, b) MPDQN_CONCAT_INNER(a, b)

// Returns the status from the enclosing function if `expr` is not OK.
#define MPDQN_RETURN_IF_ERROR(expr)                \
  do {                                             \
    ::absl::Status mpdqn_status_ = (expr);         \
    if (!mpdqn_status_.ok()) return mpdqn_status_; \
  } while (0)

// MPDQN_ASSIGN_OR_RETURN(auto x, MakeX()); returns the error status if MakeX() failed.
#define MPDQN_ASSIGN_OR_RETURN(lhs, rexpr) \
  MPDQN_ASSIGN_OR_RETURN_IMPL(MPDQN_CONCAT(mpdqn_statusor_, __LINE__), lhs, rexpr)
// `statusor` is a name and `lhs` a declaration: neither can be parenthesised.
// NOLINTBEGIN(bugprone-macro-parentheses)
#define MPDQN_ASSIGN_OR_RETURN_IMPL(statusor, lhs, rexpr) \
  auto statusor = (rexpr);                                \
  if (!statusor.ok()) return statusor.status();           \
  lhs = std::move(statusor).value()
// NOLINTEND(bugprone-macro-parentheses)

namespace mpdqn::internal {
[[noreturn]] inline void CheckFailed(const char* file, int line, const char* what,
                                     const char* detail) {
  std::fprintf(stderr, "%s:%d: check failed: %s %s\n", file, line, what, detail ? detail : "");
  std::fflush(stderr);
  std::abort();
}
}  // namespace mpdqn::internal

// Aborts with a message when a programmer's invariant does not hold.
#define MPDQN_CHECK(cond) \
  ((cond) ? (void)0 : ::mpdqn::internal::CheckFailed(__FILE__, __LINE__, #cond, nullptr))
#define MPDQN_CHECK_OK(expr)                                                           \
  do {                                                                                 \
    ::absl::Status mpdqn_check_status_ = (expr);                                       \
    if (!mpdqn_check_status_.ok())                                                     \
      ::mpdqn::internal::CheckFailed(__FILE__, __LINE__, #expr,                        \
                                     mpdqn_check_status_.ToString().c_str());          \
  } while (0)
