# mpdqn::actor — exploration, the policy actor, greedy evaluation, local and remote batched
# environments. Never links the replay memory or the agents' update code.
add_library(mpdqn_actor STATIC exploration.cc environment.cc remote_environment.cc policy_actor.cc
            evaluation.cc)
add_library(mpdqn::actor ALIAS mpdqn_actor)
target_link_libraries(mpdqn_actor PUBLIC mpdqn::nets mpdqn::env_session mpdqn::env_client)

add_executable(mpdqn-actor actor_main.cc)
target_link_libraries(mpdqn-actor PRIVATE mpdqn::actor mpdqn::wire
                      absl::flags absl::flags_parse)
