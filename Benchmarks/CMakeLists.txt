add_executable(RadGatherBenchmarks BenchRadiosity.cpp)
target_link_libraries(RadGatherBenchmarks PRIVATE RadGatherCore benchmark::benchmark)
target_compile_definitions(RadGatherBenchmarks PRIVATE RG_DATA_DIR="${PROJECT_SOURCE_DIR}/Data")
set_target_properties(RadGatherBenchmarks PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(radgather-study GatherStudy.cpp)
target_link_libraries(radgather-study PRIVATE RadGatherCore embree nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_definitions(radgather-study PRIVATE RG_DATA_DIR="${PROJECT_SOURCE_DIR}/Data")
set_target_properties(radgather-study PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
