// absl::Status ⇄ mpdqn.v1.RequestError, the in-band error of a streamed request (env server
// Session responses, learner SubmitEpisodes acknowledgements). The one place either direction
// is written.
#pragma once

#include "absl/status/status.h"
#include "mpdqn/v1/env_service.pb.h"

namespace mpdqn {

// Sets `out` from a non-OK `status` (an OK status clears it: code 0).
void StatusToProto(const absl::Status& status, v1::RequestError* out);
// OK for code 0; a code outside absl's canonical range (the value comes from another process)
// becomes kUnknown with the code named in the message.
absl::Status StatusFromProto(const v1::RequestError& error);

}  // namespace mpdqn
