add_executable(mpdqn-rollout rollout_main.cc)
target_link_libraries(mpdqn-rollout PRIVATE mpdqn::env_client mpdqn::common mpdqn::security_flags
                      absl::flags absl::flags_parse)
