add_executable(radgather radgather.cpp)
target_link_libraries(radgather PRIVATE RadGatherCore CLI11::CLI11)
set_target_properties(radgather PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
