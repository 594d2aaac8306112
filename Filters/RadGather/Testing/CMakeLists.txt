# Tests of the VTK filters, the Python package and the ParaView plugin, in VTK's module layout:
# vtk_module_build adds this directory when the module's TEST_DEPENDS (vtk.module) are found.
# Cxx/ (vtkRegressionTestImage), Python/ (pytest, pvpython, pvbatch), Data/Baseline/ (baselines).
# The ctest names are the project's own (Filters.*, Python.*, ParaView.*), labelled with the
# module's TEST_LABELS.
find_program(RG_XVFB Xvfb REQUIRED)
find_program(RG_XDPYINFO xdpyinfo REQUIRED)

set(rg_baselines "${CMAKE_CURRENT_SOURCE_DIR}/Data/Baseline")
set(rg_data "${PROJECT_SOURCE_DIR}/Data")
set(rg_tmp "${CMAKE_BINARY_DIR}/Testing/Temporary")
file(MAKE_DIRECTORY "${rg_tmp}")
# Each X test runs under its own Xvfb (Testing/run-with-x.sh: a random display number above the
# test's base, a cookie of its own, and the X set-up, never the test, retried).
set(rg_with_x ${PROJECT_SOURCE_DIR}/Testing/run-with-x.sh)
set(rg_labels ${_vtk_build_test_labels})  # vtk.module's TEST_LABELS, as VTK's own test functions read them

add_subdirectory(Cxx)
add_subdirectory(Python)

# Xvfb's lock file would refuse a second server on the same number, and run-with-x.sh would
# take another; still, the tests that start one run one at a time, which keeps their timing calm.
foreach(t IN ITEMS Filters.Rendering Filters.RenderingDropBlueFails Python.pyvista ParaView.pvbatchPlugin)
  if(TEST ${t})
    set_tests_properties(${t} PROPERTIES RESOURCE_LOCK xvfb)
  endif()
endforeach()
