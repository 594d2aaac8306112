# RadGather VTK filters: a VTK module over the Core (thin conversion layers, no algorithms),
# its Python package `radgather` and a ParaView plugin. Built against ParaView 5.11's VTK
# from Debian (paraview-dev); only the components used are requested.
include("${CMAKE_CURRENT_SOURCE_DIR}/cmake/RadGatherFindVTK.cmake")
radgather_prepare_vtk()
find_package(ParaView 5.11 REQUIRED COMPONENTS RemotingCore RemotingServerManager)
find_package(VTK REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonMisc IOCore RenderingCore
  OPTIONAL_COMPONENTS Python WrappingPythonCore)
# The module's tests (RadGather/Testing) need its TEST_DEPENDS: vtk_module_build adds them if found.
if(RADGATHER_BUILD_TESTING)
  find_package(VTK REQUIRED COMPONENTS RenderingOpenGL2 InteractionStyle TestingRendering)
  set(rg_enable_tests ON)
else()
  set(rg_enable_tests OFF)
endif()

include(GNUInstallDirs)
# VTK modules, their Python modules and the plugin are shared libraries (the Core stays a
# static, position-independent library linked into them).
set(BUILD_SHARED_LIBS ON)
set(RG_VTK_LIBDIR "${CMAKE_INSTALL_LIBDIR}")
# The Python package goes to <build>/lib/python3/site-packages/radgather.
set(RG_PYTHON_SITE "lib/python3/site-packages" CACHE INTERNAL "")
set(RADGATHER_PYTHONPATH "${CMAKE_BINARY_DIR}/${RG_PYTHON_SITE}" CACHE INTERNAL "PYTHONPATH for `import radgather`")
set(RADGATHER_PLUGIN_FILE "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/paraview-plugins/RadGather/RadGather.so"
  CACHE INTERNAL "the built ParaView plugin")

vtk_module_scan(
  MODULE_FILES     "${CMAKE_CURRENT_SOURCE_DIR}/RadGather/vtk.module"
  REQUEST_MODULES  RadGather::Filters
  PROVIDES_MODULES rg_modules
  ENABLE_TESTS     ${rg_enable_tests})

vtk_module_build(
  MODULES             ${rg_modules}
  ARCHIVE_DESTINATION "${RG_VTK_LIBDIR}"
  LIBRARY_DESTINATION "${RG_VTK_LIBDIR}"
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  CMAKE_DESTINATION   "${CMAKE_INSTALL_LIBDIR}/cmake/radgather"
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/radgather"
  ENABLE_WRAPPING     ON)

# Python: package `radgather` with the compiled module RadGatherFilters and an __init__.py.
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
vtk_module_wrap_python(
  MODULES             ${rg_modules}
  TARGET              RadGatherFilters::Python
  PYTHON_PACKAGE      radgather
  MODULE_DESTINATION  "${RG_PYTHON_SITE}"
  LIBRARY_DESTINATION "${RG_VTK_LIBDIR}"
  CMAKE_DESTINATION   "${CMAKE_INSTALL_LIBDIR}/cmake/radgather"
  INSTALL_HEADERS     OFF
  BUILD_STATIC        OFF)

set(RG_PY_FILES __init__.py progress.py)
foreach(f IN LISTS RG_PY_FILES)
  configure_file(Python/radgather/${f} "${CMAKE_BINARY_DIR}/${RG_PYTHON_SITE}/radgather/${f}" COPYONLY)
endforeach()

# ParaView plugin: client-server wrapping and server-manager XML of the same module.
paraview_plugin_scan(
  PLUGIN_FILES      "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
  ENABLE_BY_DEFAULT ON
  HIDE_PLUGINS_FROM_CACHE ON
  PROVIDES_PLUGINS  rg_plugins)
paraview_plugin_build(
  PLUGINS                   ${rg_plugins}
  RUNTIME_DESTINATION       "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION       "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY      "paraview-plugins"
  DISABLE_XML_DOCUMENTATION ON
  TARGET                    RadGatherPlugins)
