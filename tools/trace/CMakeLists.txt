# mpdqn-trace-replay: a reference training trace replayed through the agent, event by event.
add_executable(mpdqn-trace-replay trace_replay_main.cc)
target_link_libraries(mpdqn-trace-replay PRIVATE mpdqn::single_process absl::flags absl::flags_parse
                      protobuf::libprotobuf)
