add_library(mpdqn_process_testing STATIC process.cc)
target_link_libraries(mpdqn_process_testing PUBLIC mpdqn::common absl::time)
