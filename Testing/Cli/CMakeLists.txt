# End-to-end tests of the radgather command line (Apps/radgather.cpp): exit codes, messages and
# output files. Their own binary, RadGatherCliTests; the ctest names are the GoogleTest names (Cli.*).
include(GoogleTest)
add_executable(RadGatherCliTests TestCli.cpp)
target_include_directories(RadGatherCliTests PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Core)  # TestScenes.h
target_link_libraries(RadGatherCliTests PRIVATE RadGatherCore nlohmann_json::nlohmann_json
  GTest::gtest GTest::gtest_main)
target_compile_definitions(RadGatherCliTests PRIVATE
  RG_DATA_DIR="${PROJECT_SOURCE_DIR}/Data"
  RG_CLI="$<TARGET_FILE:radgather>")
add_dependencies(RadGatherCliTests radgather)
gtest_discover_tests(RadGatherCliTests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
