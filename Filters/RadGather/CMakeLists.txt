set(classes
  vtkRGSceneReader
  vtkRGMesher
  vtkRGRadiosity
  vtkRGGather
  vtkRGEXRReader
  vtkRGEXRWriter)

vtk_module_add_module(RadGather::Filters
  CLASSES         ${classes}
  PRIVATE_HEADERS vtkRGConvert.h
  SOURCES         vtkRGConvert.cxx)
vtk_module_link(RadGather::Filters PRIVATE RadGatherCore)
vtk_module_compile_options(RadGather::Filters PRIVATE -Wall -Wextra -Wno-unused-parameter)
