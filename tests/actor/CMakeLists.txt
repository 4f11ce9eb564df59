add_executable(actor_test actor_test.cc)
target_link_libraries(actor_test PRIVATE mpdqn::actor GTest::gtest_main)
gtest_discover_tests(actor_test DISCOVERY_TIMEOUT 120)
