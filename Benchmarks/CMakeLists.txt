add_executable(RadGatherBenchmarks BenchRadiosity.cpp)
target_link_libraries(RadGatherBenchmarks PRIVATE RadGatherCore benchmark::benchmark)
target_compile_definitions(RadGatherBenchmarks PRIVATE RG_DATA_DIR="${PROJECT_SOURCE_DIR}/Data")
set_target_properties(RadGatherBenchmarks PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
