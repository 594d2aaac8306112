include(GoogleTest)
set(RG_TEST_SOURCES
  TestGeometry.cpp
  TestMeshing.cpp
  TestRayScene.cpp
  TestFormFactor.cpp
  TestRadiosity.cpp
  TestCli.cpp
)
foreach(_opt TestSampling.cpp TestSceneIO.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_opt})
    list(APPEND RG_TEST_SOURCES ${_opt})
  endif()
endforeach()
add_executable(RadGatherCoreTests ${RG_TEST_SOURCES})
target_link_libraries(RadGatherCoreTests PRIVATE RadGatherCore GTest::gtest GTest::gtest_main)
target_compile_definitions(RadGatherCoreTests PRIVATE
  RG_DATA_DIR="${PROJECT_SOURCE_DIR}/Data"
  RG_CLI="$<TARGET_FILE:radgather>")
add_dependencies(RadGatherCoreTests radgather)
gtest_discover_tests(RadGatherCoreTests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
