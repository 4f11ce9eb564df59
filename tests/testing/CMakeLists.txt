add_library(mpdqn_process_testing STATIC process.cc)
target_link_libraries(mpdqn_process_testing PUBLIC mpdqn::common absl::time)

# Golden-data reading (JSON-lines and JSON, plain or gzip) for the parity tests.
find_package(ZLIB REQUIRED)
add_library(mpdqn_golden_testing STATIC golden.cc)
target_link_libraries(mpdqn_golden_testing PUBLIC mpdqn::common protobuf::libprotobuf GTest::gtest
                      ZLIB::ZLIB)
target_compile_definitions(mpdqn_golden_testing PUBLIC MPDQN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Status matchers (IsOk, StatusIs, ASSERT_OK_AND_ASSIGN) for every test: gMock, header only.
add_library(mpdqn_status_testing INTERFACE)
target_link_libraries(mpdqn_status_testing INTERFACE GTest::gmock GTest::gtest absl::status)
