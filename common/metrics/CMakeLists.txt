# mpdqn::metrics — the Prometheus pull endpoint every binary can serve (prometheus-cpp, Debian's
# prometheus-cpp-dev), and its flags. Torch-free.
find_package(prometheus-cpp CONFIG REQUIRED)
add_library(mpdqn_metrics STATIC metrics_server.cc metrics_flags.cc)
add_library(mpdqn::metrics ALIAS mpdqn_metrics)
target_link_libraries(mpdqn_metrics PUBLIC mpdqn::common PRIVATE mpdqn::grpc_util prometheus-cpp::core
                      absl::flags)
