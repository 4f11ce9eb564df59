#include "common/wire/status_wire.h"

#include "absl/strings/str_cat.h"

namespace mpdqn {

void StatusToProto(const absl::Status& status, v1::RequestError* out) {
  out->set_code(static_cast<int32_t>(status.code()));
  out->set_message(status.ok() ? std::string() : std::string(status.message()));
}

absl::Status StatusFromProto(const v1::RequestError& error) {
  const int32_t code = error.code();
  if (code == 0) return absl::OkStatus();
  // absl::StatusCode's canonical values are 1..16.
  if (code < 1 || code > static_cast<int32_t>(absl::StatusCode::kUnauthenticated)) {
    return absl::UnknownError(absl::StrCat("(code ", code, ") ", error.message()));
  }
  return absl::Status(static_cast<absl::StatusCode>(code), error.message());
}

}  // namespace mpdqn
