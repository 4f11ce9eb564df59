# mpdqn::agents — P-DQN family and PA-DDPG updates.
add_library(mpdqn_agents STATIC agent.cc agent_options.cc pdqn_agent.cc paddpg_agent.cc)
add_library(mpdqn::agents ALIAS mpdqn_agents)
target_link_libraries(mpdqn_agents PUBLIC mpdqn::nets mpdqn::replay)
