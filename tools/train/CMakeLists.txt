add_executable(mpdqn-train train_main.cc)
target_link_libraries(mpdqn-train PRIVATE mpdqn::single_process absl::flags absl::flags_parse)
