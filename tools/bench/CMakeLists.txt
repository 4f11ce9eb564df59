find_package(benchmark REQUIRED)
add_executable(mpdqn-bench-env bench_env.cc)
target_link_libraries(mpdqn-bench-env PRIVATE mpdqn::env_service mpdqn::env_client benchmark::benchmark)
