# RadGather Core: plain C++, no VTK, in folders that show the architecture: geometry/ (primitives,
# form factors, the Embree ray scene), sampling/ (random numbers and samplers), scene/ (OBJ and MGF input,
# CGAL meshing, export), radiosity/ (the hierarchical solver), gather/ (the final gather), io/
# (images, VTP, reports). Includes name the folder: #include "gather/Estimator.h".
# CGAL-heavy code lives in scene/Meshing.cpp alone (the build runs on 2 cores).
set(RG_CORE_SOURCES
  Options.cpp
  scene/ParseUtil.cpp
  scene/SceneIO.cpp
  scene/MgfReader.cpp
  scene/MgfPrimitives.cpp
  scene/Colorimetry.cpp
  scene/Meshing.cpp
  geometry/RayScene.cpp
  radiosity/Shaft.cpp
  geometry/FormFactor.cpp
  radiosity/Radiosity.cpp
  radiosity/Linking.cpp
  radiosity/Closure.cpp
  radiosity/SourceDetail.cpp
  radiosity/Solution.cpp
  radiosity/Cluster.cpp
  io/VtpWriter.cpp
  io/Stats.cpp
  io/SolutionFile.cpp
  sampling/Sampling.cpp
  sampling/Random.cpp
  sampling/PiecewiseConstant2D.cpp
  geometry/SolidAngle.cpp
  io/Image.cpp
  gather/Gather.cpp
  scene/SceneExport.cpp
  gather/GatherKernel.cpp
  gather/LinkMethods.cpp
  gather/Registry.cpp
  gather/Hemisphere.cpp
  gather/NextEvent.cpp
  gather/HemisphereGuide.cpp
  gather/DirectLight.cpp
  gather/FormFactors.cpp
  gather/LinkImportance.cpp
  gather/LinkMis.cpp
  gather/RadiosityDisplay.cpp
  gather/TileRenderer.cpp
)

add_library(RadGatherCore STATIC ${RG_CORE_SOURCES})
target_include_directories(RadGatherCore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(RadGatherCore
  PUBLIC glm::glm TBB::tbb Threads::Threads
  PRIVATE embree CGAL::CGAL nlohmann_json::nlohmann_json
          OpenEXR::OpenEXR PNG::PNG)
target_compile_options(RadGatherCore PRIVATE -Wall -Wextra -Wno-unused-parameter)
