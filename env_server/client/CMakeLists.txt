# mpdqn::env_client — the client of EnvService (actors, tools, tests, benchmarks).
add_library(mpdqn_env_client STATIC env_client.cc)
add_library(mpdqn::env_client ALIAS mpdqn_env_client)
target_link_libraries(mpdqn_env_client PUBLIC mpdqn::proto mpdqn::grpc_util PRIVATE mpdqn::wire)
