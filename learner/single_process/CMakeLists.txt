# mpdqn::single_process — the in-process wiring of actor and learner (mpdqn-train, tests).
add_library(mpdqn_single_process STATIC trainer.cc)
add_library(mpdqn::single_process ALIAS mpdqn_single_process)
target_link_libraries(mpdqn_single_process PUBLIC mpdqn::training mpdqn::actor)
