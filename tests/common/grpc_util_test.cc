#include "common/grpc/grpc_util.h"

#include <gtest/gtest.h>

namespace mpdqn {
namespace {

TEST(GrpcUtil, LoopbackDetection) {
  EXPECT_TRUE(IsLoopbackAddress("127.0.0.1"));
  EXPECT_TRUE(IsLoopbackAddress("127.1.2.3"));
  EXPECT_TRUE(IsLoopbackAddress("localhost"));
  EXPECT_TRUE(IsLoopbackAddress("::1"));
  EXPECT_FALSE(IsLoopbackAddress("0.0.0.0"));
  EXPECT_FALSE(IsLoopbackAddress("10.0.0.1"));
}

TEST(GrpcUtil, ServerConfigEnforcesTheSecurityRules) {
  ServerConfig c;
  EXPECT_TRUE(c.Validate().ok());
  c.address = "0.0.0.0";
  EXPECT_EQ(c.Validate().code(), absl::StatusCode::kInvalidArgument);
  c.auth_token = "t";
  EXPECT_TRUE(c.Validate().ok());
  c.auth_token.clear();
  c.insecure = true;
  EXPECT_TRUE(c.Validate().ok());
  c.tls_cert_file = "cert.pem";
  EXPECT_EQ(c.Validate().code(), absl::StatusCode::kInvalidArgument);
  c = ServerConfig();
  c.port = 70000;
  EXPECT_FALSE(c.Validate().ok());
  c = ServerConfig();
  c.max_threads = 2;
  EXPECT_FALSE(c.Validate().ok());
  c = ServerConfig();
  c.max_streams_per_connection = 0;
  EXPECT_FALSE(c.Validate().ok());
}

TEST(GrpcUtil, StatusRoundTrip) {
  absl::Status s = absl::InvalidArgumentError("bad");
  EXPECT_EQ(FromGrpcStatus(ToGrpcStatus(s)), s);
  EXPECT_TRUE(FromGrpcStatus(ToGrpcStatus(absl::OkStatus())).ok());
}

}  // namespace
}  // namespace mpdqn
