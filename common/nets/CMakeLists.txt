# mpdqn::nets — the torch models both actors and the learner need. The only LibTorch code
# outside learner/.
add_library(mpdqn_nets STATIC mlp.cc q_network.cc ddpg_nets.cc policy.cc network_options.cc flat_parameters.cc runtime.cc)
add_library(mpdqn::nets ALIAS mpdqn_nets)
target_link_libraries(mpdqn_nets PUBLIC mpdqn::common ${TORCH_LIBRARIES} ${CMAKE_DL_LIBS})
target_include_directories(mpdqn_nets SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
