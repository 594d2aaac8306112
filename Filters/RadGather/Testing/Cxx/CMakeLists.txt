# ---- C++: the radiosity-coloured mesh against a baseline image (vtkRegressionTestImage) ----
add_executable(TestRGRendering TestRGRendering.cxx)
target_link_libraries(TestRGRendering PRIVATE RadGather::Filters VTK::RenderingCore
  VTK::RenderingOpenGL2 VTK::InteractionStyle VTK::TestingRendering)
vtk_module_autoinit(TARGETS TestRGRendering MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle)

set(rg_render_args $<TARGET_FILE:TestRGRendering> ${rg_data}/cornell_box.obj
  -V ${rg_baselines}/TestRGRendering.png -T ${rg_tmp})
add_test(NAME Filters.Rendering COMMAND ${rg_with_x} 110 ${rg_render_args})
# The same picture without its blue channel must fail the comparison (and say so).
add_test(NAME Filters.RenderingDropBlueFails COMMAND ${rg_with_x} 130 ${rg_render_args} --drop-blue)
set_tests_properties(Filters.RenderingDropBlueFails PROPERTIES
  PASS_REGULAR_EXPRESSION "vtkRegressionTestImage: failed \\(blue dropped\\)")
set_tests_properties(Filters.Rendering Filters.RenderingDropBlueFails PROPERTIES TIMEOUT 120
  LABELS "${rg_labels}")
if(RADGATHER_SANITIZE)
  # No leak check for the two image tests under scripts/sanitize.sh: LeakSanitizer's tracer died
  # with signal 11 at exit with Mesa's render threads running ("LeakSanitizer has encountered a
  # fatal error"), in two fresh-clone runs of scripts/test.sh in a row (once in each test; reruns
  # passed). AddressSanitizer still checks every access; the filters' leak check is
  # Filters.Pipeline, which renders nothing. (A later option wins in ASAN_OPTIONS.)
  set_tests_properties(Filters.Rendering Filters.RenderingDropBlueFails PROPERTIES
    ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::detect_leaks=0")
endif()

# ---- C++: the pipeline without rendering and each filter's bad input (the filters' leak check
# under scripts/sanitize.sh) ----
add_executable(TestRGPipeline TestRGPipeline.cxx)
target_link_libraries(TestRGPipeline PRIVATE RadGather::Filters VTK::CommonCore VTK::CommonDataModel)
add_test(NAME Filters.Pipeline COMMAND TestRGPipeline ${rg_data}/cornell_box.obj ${rg_tmp})
set_tests_properties(Filters.Pipeline PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "pipeline ok"
  LABELS "${rg_labels}")
