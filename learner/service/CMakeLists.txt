# mpdqn::learner_service — the Learner (update thread, submissions, policy snapshots, status,
# checkpoints) and its gRPC edge; the mpdqn-learner binary.
add_library(mpdqn_learner_service STATIC learner.cc learner_service.cc checkpoint_store.cc)
add_library(mpdqn::learner_service ALIAS mpdqn_learner_service)
target_link_libraries(mpdqn_learner_service PUBLIC mpdqn::training mpdqn::wire mpdqn::grpc_util
                      PRIVATE mpdqn::policy_wire)

add_executable(mpdqn-learner learner_main.cc)
target_link_libraries(mpdqn-learner PRIVATE mpdqn::learner_service mpdqn::env_client mpdqn::security_flags
                      absl::flags absl::flags_parse)
