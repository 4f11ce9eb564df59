// The security flags every binary that serves or connects shares, defined once here:
//   --auth_token_file                bearer token: servers require it, clients send it (trailing
//                                    whitespace stripped; the file must be mode 0600 or tighter)
//   --auth_token                     the same on the command line (deprecated: warned; visible
//                                    in ps; the file wins)
//   --allow_plaintext_token          send or accept the token without TLS on a non-loopback
//                                    address (refused otherwise)
//   --tls_cert, --tls_key            this process's certificate and key (PEM): its servers serve
//                                    them; as a client it presents them when --tls_ca is set
//   --tls_client_ca                  servers: require client certificates signed by this CA
//                                    (mutual TLS)
//   --tls_ca                         clients: connect with TLS, trusting this CA; the server's
//                                    name or IP must be in its certificate's SAN
// and the limits of every server (ServerConfig):
//   --max_calls_per_peer (1024), --grpc_memory_quota_mb (512), --max_connection_idle_s (300),
//   --max_connection_age_s (0 = never)
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "common/grpc/grpc_util.h"

namespace mpdqn {

absl::StatusOr<std::string> TokenFromFlags();
// Token, certificate, key, client CA and limits for a server this process runs.
absl::Status ServerSecurityFromFlags(ServerConfig* server);
// Token, CA and (with a CA) client certificate for `target`.
absl::StatusOr<ChannelConfig> ChannelFromFlags(const std::string& target);

}  // namespace mpdqn
