# mpdqn::wire — conversions between in-memory types and mpdqn.v1 messages, each written once:
# episodes and statuses (mpdqn::wire), networks and weights (mpdqn::policy_wire); all torch-free.
add_library(mpdqn_wire STATIC episode_wire.cc status_wire.cc)
add_library(mpdqn::wire ALIAS mpdqn_wire)
target_link_libraries(mpdqn_wire PUBLIC mpdqn::common mpdqn::proto)

if(NOT MPDQN_TORCH_FREE)
  add_library(mpdqn_policy_wire STATIC policy_wire.cc)
  add_library(mpdqn::policy_wire ALIAS mpdqn_policy_wire)
  target_link_libraries(mpdqn_policy_wire PUBLIC mpdqn::network_config mpdqn::proto)
endif()
