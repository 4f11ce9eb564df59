add_executable(mpdqn-train train_main.cc)
target_link_libraries(mpdqn-train PRIVATE mpdqn::training mpdqn::actor absl::flags absl::flags_parse)
