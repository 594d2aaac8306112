# Tests of the VTK filters, the Python package and the ParaView plugin (issue 4).
include("${PROJECT_SOURCE_DIR}/Filters/cmake/RadGatherFindVTK.cmake")
radgather_prepare_vtk()
find_package(VTK REQUIRED COMPONENTS RenderingCore RenderingOpenGL2 InteractionStyle TestingRendering)
find_program(RG_XVFB Xvfb REQUIRED)
find_program(RG_XDPYINFO xdpyinfo REQUIRED)
find_program(RG_PVPYTHON pvpython)
find_program(RG_PVBATCH pvbatch)

set(rg_baselines "${PROJECT_SOURCE_DIR}/Testing/Data/Baseline")
set(rg_data "${PROJECT_SOURCE_DIR}/Data")
set(rg_pytests "${PROJECT_SOURCE_DIR}/Testing/Python")
set(rg_tmp "${CMAKE_BINARY_DIR}/Testing/Temporary")
file(MAKE_DIRECTORY "${rg_tmp}")

# ---- C++: the radiosity-coloured mesh against a baseline image (vtkRegressionTestImage) ----
add_executable(TestRGRendering TestRGRendering.cxx)
target_link_libraries(TestRGRendering PRIVATE RadGather::Filters VTK::RenderingCore
  VTK::RenderingOpenGL2 VTK::InteractionStyle VTK::TestingRendering)
vtk_module_autoinit(TARGETS TestRGRendering MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle)

# Each X test runs under its own Xvfb (Testing/run-with-x.sh: a random display number above the
# test's base, a cookie of its own, and the X set-up, never the test, retried).
set(rg_with_x ${PROJECT_SOURCE_DIR}/Testing/run-with-x.sh)
set(rg_render_args $<TARGET_FILE:TestRGRendering> ${rg_data}/cornell_box.obj
  -V ${rg_baselines}/TestRGRendering.png -T ${rg_tmp})
add_test(NAME Filters.Rendering COMMAND ${rg_with_x} 110 ${rg_render_args})
# The same picture without its blue channel must fail the comparison (and say so).
add_test(NAME Filters.RenderingDropBlueFails COMMAND ${rg_with_x} 130 ${rg_render_args} --drop-blue)
set_tests_properties(Filters.RenderingDropBlueFails PROPERTIES
  PASS_REGULAR_EXPRESSION "vtkRegressionTestImage: failed \\(blue dropped\\)")
set_tests_properties(Filters.Rendering Filters.RenderingDropBlueFails PROPERTIES TIMEOUT 120)

# ---- Python: pytest with Debian's /usr/bin/python3 and the build's radgather package ------
set(rg_pyenv
  "PYTHONPATH=${RADGATHER_PYTHONPATH}"
  "RG_CLI=$<TARGET_FILE:radgather>"
  "RG_DATA_DIR=${rg_data}"
  "RG_BASELINE_DIR=${rg_baselines}"
  "RG_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "RG_BUILD_DIR=${CMAKE_BINARY_DIR}")
foreach(t IN ITEMS filters image_compare progress pyvista registry options_surface solution_file)
  add_test(NAME Python.${t}
    COMMAND ${RG_SYSTEM_PYTHON} -m pytest -q -rs -p no:cacheprovider ${rg_pytests}/test_${t}.py)
  set_tests_properties(Python.${t} PROPERTIES ENVIRONMENT "${rg_pyenv}" TIMEOUT 600)
endforeach()
# pip cannot reach PyPI: pytest skips the pyvista tests and ctest reports them as skipped.
set_tests_properties(Python.pyvista PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED \\[[0-9]+\\].*PyPI")

# ---- ParaView: import in pvpython, the plugin in pvbatch on the Cornell box ----------------
if(RG_PVPYTHON)
  add_test(NAME ParaView.pvpythonImport
    COMMAND ${RG_PVPYTHON} --force-offscreen-rendering ${rg_pytests}/pv_import.py)
  set_tests_properties(ParaView.pvpythonImport PROPERTIES ENVIRONMENT "${rg_pyenv}" TIMEOUT 120
    PASS_REGULAR_EXPRESSION "radgather import ok")
endif()
if(RG_PVBATCH)
  add_test(NAME ParaView.pvbatchPlugin
    COMMAND ${rg_with_x} 170 ${RG_PVBATCH} ${rg_pytests}/pv_plugin_pipeline.py
            ${RADGATHER_PLUGIN_FILE} ${rg_data}/cornell_box.obj ${rg_baselines}/cornell_nee_64.exr)
  set_tests_properties(ParaView.pvbatchPlugin PROPERTIES ENVIRONMENT "${rg_pyenv}" TIMEOUT 300
    PASS_REGULAR_EXPRESSION "pvbatch pipeline ok")
endif()

# Xvfb's lock file would refuse a second server on the same number, and run-with-x.sh would
# take another; still, the tests that start one run one at a time, which keeps their timing calm.
foreach(t IN ITEMS Filters.Rendering Filters.RenderingDropBlueFails Python.pyvista ParaView.pvbatchPlugin)
  if(TEST ${t})
    set_tests_properties(${t} PROPERTIES RESOURCE_LOCK xvfb)
  endif()
endforeach()
