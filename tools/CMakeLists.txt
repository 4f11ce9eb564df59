# tools/: command-line programs (rollout, benchmarks, ...). No library code others depend on.
add_subdirectory(rollout)
add_subdirectory(train)
add_subdirectory(ctl)
if(MPDQN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
add_subdirectory(trace)
add_subdirectory(sensitivity)
