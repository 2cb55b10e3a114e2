find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(imutrack_tests
  s3_test.cpp)
target_link_libraries(imutrack_tests PRIVATE imutrack_commands GTest::gtest_main imutrack_warnings)
target_compile_definitions(imutrack_tests PRIVATE
  IMUTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IMUTRACK_BINARY="$<TARGET_FILE:imutrack>")
gtest_discover_tests(imutrack_tests DISCOVERY_TIMEOUT 60)
