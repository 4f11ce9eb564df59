# mpdqn::learner_service — the Learner (the update thread) over its parts (EpisodeIntake,
# PolicyPublisher, LearnerStats, Recovery) and its gRPC edge; the mpdqn-learner binary.
# The learner's table of partial episodes (torch-free: the actor tests check streams with it).
add_library(mpdqn_open_episodes STATIC open_episodes.cc)
add_library(mpdqn::open_episodes ALIAS mpdqn_open_episodes)
target_link_libraries(mpdqn_open_episodes PUBLIC mpdqn::proto mpdqn::common)

add_library(mpdqn_learner_service STATIC learner.cc episode_intake.cc learner_stats.cc
            policy_publisher.cc recovery.cc learner_service.cc)
add_library(mpdqn::learner_service ALIAS mpdqn_learner_service)
target_link_libraries(mpdqn_learner_service PUBLIC mpdqn::training mpdqn::wire mpdqn::grpc_util
                      mpdqn::learner_storage mpdqn::open_episodes mpdqn::policy_wire
                      mpdqn::metrics)

add_executable(mpdqn-learner learner_main.cc)
target_link_libraries(mpdqn-learner PRIVATE mpdqn::learner_service mpdqn::env_client mpdqn::security_flags
                      mpdqn::metrics
                      absl::flags absl::flags_parse)
