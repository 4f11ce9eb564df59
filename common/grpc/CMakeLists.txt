# mpdqn::grpc_util — status conversion, secure server start-up, channels with auth/keepalive.
add_library(mpdqn_grpc_util STATIC grpc_util.cc)
add_library(mpdqn::grpc_util ALIAS mpdqn_grpc_util)
target_link_libraries(mpdqn_grpc_util PUBLIC mpdqn::common gRPC::grpc++ gRPC::grpc++_reflection
                      absl::time)
