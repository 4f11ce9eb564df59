add_executable(actor_test actor_test.cc)
target_link_libraries(actor_test PRIVATE mpdqn::actor GTest::gtest_main)
gtest_discover_tests(actor_test DISCOVERY_TIMEOUT 120)

add_executable(actor_runtime_test actor_runtime_test.cc)
target_link_libraries(actor_runtime_test PRIVATE mpdqn::actor mpdqn::env_service mpdqn::wire
                      mpdqn::policy_wire mpdqn::open_episodes GTest::gtest_main)
gtest_discover_tests(actor_runtime_test DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 120)
