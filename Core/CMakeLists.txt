# RadGather Core: plain C++, no VTK.
# CGAL-heavy code lives in Meshing.cpp alone (the build runs on 2 cores).
set(RG_CORE_SOURCES
  SceneIO.cpp
  Meshing.cpp
  RayScene.cpp
  Shaft.cpp
  FormFactor.cpp
  Radiosity.cpp
  VtpWriter.cpp
  Stats.cpp
  Sampling.cpp
  Image.cpp
  Gather.cpp
  SceneExport.cpp
  gather/GatherKernel.cpp
  gather/LinkMethods.cpp
  gather/Registry.cpp
  gather/Hemisphere.cpp
  gather/NextEvent.cpp
  gather/FormFactors.cpp
  gather/LinkImportance.cpp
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
