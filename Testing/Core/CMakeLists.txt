# GoogleTest tests of the Core, in folders that mirror Core's (geometry/, sampling/, scene/,
# radiosity/, gather/, io/), built into one binary, RadGatherCoreTests. Shared by them: TestScenes.h
# (scene builders, temporary files) and ChiSquare.h (the chi-square harness).
include(GoogleTest)
add_executable(RadGatherCoreTests
  geometry/TestGeometry.cpp
  geometry/TestFormFactor.cpp
  geometry/TestRayScene.cpp
  sampling/TestSampling.cpp
  sampling/TestPiecewiseConstant2D.cpp
  scene/TestSceneIO.cpp
  scene/TestMgf.cpp
  scene/TestMgfPrimitives.cpp
  scene/TestMeshing.cpp
  scene/TestImprint.cpp
  radiosity/TestRadiosity.cpp
  radiosity/TestCluster.cpp
  radiosity/TestClosure.cpp
  radiosity/TestLights.cpp
  radiosity/TestContact.cpp
  radiosity/TestShaft.cpp
  radiosity/TestSourceDetail.cpp
  gather/TestGather.cpp
  gather/TestLinearRead.cpp
  io/TestImage.cpp
  io/TestSolutionFile.cpp
  TestFuzzRegressions.cpp
)
target_include_directories(RadGatherCoreTests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/Testing/Fuzz)  # FuzzInput.h, for TestFuzzRegressions.cpp
target_link_libraries(RadGatherCoreTests PRIVATE RadGatherCore OpenEXR::OpenEXR PNG::PNG
  nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(RadGatherCoreTests PRIVATE
  RG_DATA_DIR="${PROJECT_SOURCE_DIR}/Data"
  RG_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/Testing/Data"
  RG_FUZZ_CORPUS_DIR="${PROJECT_SOURCE_DIR}/Testing/Fuzz/corpus")
gtest_discover_tests(RadGatherCoreTests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
