// gRPC helpers shared by every server and client: absl::Status <-> grpc::Status at the edge,
// server start-up with the project's security rules (loopback by default; another address
// needs a bearer token or an explicit insecure flag; optional TLS), keepalive, message-size
// limits, health and reflection services; channels and per-call contexts with token and
// deadline.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "grpcpp/grpcpp.h"

namespace mpdqn {

grpc::Status ToGrpcStatus(const absl::Status& status);
absl::Status FromGrpcStatus(const grpc::Status& status);

// True for 127.0.0.0/8, ::1 and "localhost".
bool IsLoopbackAddress(const std::string& host);
// The host of a channel target ("host:port", "[v6]:port", "dns:///host:port", "ipv4:a:p");
// "localhost" for unix: targets (never leave the machine).
std::string TargetHost(const std::string& target);

struct ServerConfig {
  std::string address = "127.0.0.1";  // host to bind
  int port = 0;                       // 0 = pick a free port
  std::string auth_token;             // when set, every call needs "authorization: Bearer <t>"
  bool insecure = false;              // allow a non-loopback address without a token
  // Accept the token over plaintext on a non-loopback address (anyone on the path can read it
  // and use it); refused without this.
  bool allow_plaintext_token = false;
  std::string tls_cert_file, tls_key_file;  // PEM files; both or neither
  // With TLS: require every client to present a certificate signed by this CA (mutual TLS).
  std::string tls_client_ca_file;
  int max_message_bytes = 16 << 20;
  absl::Duration keepalive_time = absl::Seconds(20);
  absl::Duration keepalive_timeout = absl::Seconds(10);
  // Bounds what any number of clients can make the server hold: threads of the synchronous
  // server (each open stream holds one; beyond it new calls get RESOURCE_EXHAUSTED) and
  // concurrent streams per connection.
  int max_threads = 4096;
  int max_streams_per_connection = 256;
  // Calls one peer address may have open at once, over all its connections (ServerDoor;
  // 0 = no cap). A local cluster's actors share 127.0.0.1: each holds about three.
  int max_calls_per_peer = 1024;
  // Memory gRPC may use for this server's connections and calls (its resource quota); past
  // it, gRPC refuses new work instead of growing.
  int64_t memory_quota_bytes = int64_t{512} << 20;
  // A connection with no open call for this long is closed (GOAWAY; clients reconnect on
  // their next call). Infinite = never.
  absl::Duration max_connection_idle = absl::Minutes(5);
  // A connection older than this is closed after `max_connection_age_grace` more for its open
  // calls to end. Infinite (the default) = never: actors hold their streams for hours.
  absl::Duration max_connection_age = absl::InfiniteDuration();
  absl::Duration max_connection_age_grace = absl::Seconds(30);
  // Pings without data closer than 5 s apart are strikes; after this many the connection is
  // closed (GOAWAY "too_many_pings"). Clients of this project ping every keepalive_time.
  int max_ping_strikes = 2;
  // Refuses non-loopback binds without a token or `insecure`, a token in plaintext on a
  // non-loopback address without `allow_plaintext_token`, half-given TLS, and a client CA
  // without TLS.
  absl::Status Validate() const;
  // One line for the start-up log: plaintext / TLS (server certificate only) / mutual TLS, and
  // whether a token is required.
  std::string SecurityMode() const;
};

// Reads a token from a file (trailing whitespace stripped); NotFound/InvalidArgument on error,
// also when others may read or write it, or its group may (read is allowed to the group only
// when root owns the file: a secret mounted for a group). chmod 600 passes.
absl::StatusOr<std::string> ReadTokenFile(const std::string& path);

class ServerDoor;
struct StartedServer {
  std::unique_ptr<grpc::Server> server;
  int port = 0;  // the bound port
  ServerDoor* door = nullptr;  // owned by `server`: what its door refused
};

// Validates `config`, registers `services`, enables the standard health service (status
// SERVING) and reflection behind the ServerDoor (the token and the per-peer cap), with the
// connection limits of `config`, binds and starts. Unavailable if the port cannot be bound.
absl::StatusOr<StartedServer> StartServer(const ServerConfig& config,
                                          const std::vector<grpc::Service*>& services);

// Writes the bound `port` to `path` through a temp file and a rename, so a launcher polling the
// file never reads it half written. Does nothing when `path` is empty.
void WritePortFile(const std::string& path, int port);

// Unauthenticated unless `token` is empty or the call carries "authorization: Bearer <token>".
grpc::Status CheckAuth(const grpc::ServerContextBase& context, const std::string& token);

struct ChannelConfig {
  std::string target;      // host:port
  std::string auth_token;  // sent as a bearer token when set
  std::string tls_ca_file; // PEM root certificate: use TLS when set (the server's name or IP
                           // must be in its certificate's SAN)
  std::string tls_cert_file, tls_key_file;  // this client's certificate (mutual TLS), both or
                                            // neither, with tls_ca_file
  // Send the token over plaintext to a non-loopback host (refused without this, as gRPC's own
  // call credentials refuse it).
  bool allow_plaintext_token = false;
  int max_message_bytes = 16 << 20;
  absl::Duration keepalive_time = absl::Seconds(20);
  absl::Duration keepalive_timeout = absl::Seconds(10);
  // InvalidArgument for an empty target, a half-given client certificate or one without
  // tls_ca_file, a token in plaintext to a non-loopback host without allow_plaintext_token.
  absl::Status Validate() const;
  // One line for the start-up log, as ServerConfig::SecurityMode.
  std::string SecurityMode() const;
};

// Validate(), then the channel; NotFound for an unreadable PEM file.
absl::StatusOr<std::shared_ptr<grpc::Channel>> MakeChannel(const ChannelConfig& config);

// Adds the bearer token (if any) and, when `deadline` is finite, a deadline from now.
void PrepareContext(grpc::ClientContext* context, const ChannelConfig& config,
                    absl::Duration deadline);

}  // namespace mpdqn
