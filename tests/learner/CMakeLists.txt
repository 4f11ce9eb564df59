# Learner tests: agent parity with the golden updates, replay, update building blocks.
add_executable(agent_parity_test agent_parity_test.cc)
target_link_libraries(agent_parity_test PRIVATE mpdqn::agents mpdqn_golden_testing GTest::gtest_main)
gtest_discover_tests(agent_parity_test DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
