# mpdqn::wire — conversions between in-memory types and mpdqn.v1 messages.
add_library(mpdqn_wire STATIC episode_wire.cc)
add_library(mpdqn::wire ALIAS mpdqn_wire)
target_link_libraries(mpdqn_wire PUBLIC mpdqn::common mpdqn::proto)
