add_executable(mpdqnctl mpdqnctl_main.cc)
target_link_libraries(mpdqnctl PRIVATE mpdqn::proto mpdqn::grpc_util mpdqn::security_flags absl::flags
                      absl::flags_parse)
