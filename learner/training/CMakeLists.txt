# mpdqn::training — LearnerCore: replay + agent + rate limiter.
add_library(mpdqn_training STATIC learner_core.cc rate_limiter.cc)
add_library(mpdqn::training ALIAS mpdqn_training)
target_link_libraries(mpdqn_training PUBLIC mpdqn::agents)
