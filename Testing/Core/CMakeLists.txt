include(GoogleTest)
add_executable(RadGatherCoreTests
  TestGeometry.cpp
  TestSceneIO.cpp
  TestMgf.cpp
  TestMeshing.cpp
  TestRayScene.cpp
  TestFormFactor.cpp
  TestRadiosity.cpp
  TestSampling.cpp
  TestImage.cpp
  TestGather.cpp
  TestCluster.cpp
)
target_link_libraries(RadGatherCoreTests PRIVATE RadGatherCore OpenEXR::OpenEXR PNG::PNG
  nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(RadGatherCoreTests PRIVATE
  RG_DATA_DIR="${PROJECT_SOURCE_DIR}/Data"
  RG_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/Testing/Data")
gtest_discover_tests(RadGatherCoreTests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
