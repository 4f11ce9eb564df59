# Domain tests: parity with the golden data, conformance over every registered domain.
function(mpdqn_domain_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE mpdqn::domains mpdqn_golden_testing GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

mpdqn_domain_test(platform_parity_test)
mpdqn_domain_test(goal_parity_test)
mpdqn_domain_test(conformance_test)
mpdqn_domain_test(hfo_parity_test)
mpdqn_domain_test(hfo_test)
