# mpdqn::replay — replay memory with Monte-Carlo returns.
add_library(mpdqn_replay STATIC replay_memory.cc)
add_library(mpdqn::replay ALIAS mpdqn_replay)
target_link_libraries(mpdqn_replay PUBLIC mpdqn::common ${TORCH_LIBRARIES})
target_include_directories(mpdqn_replay SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
