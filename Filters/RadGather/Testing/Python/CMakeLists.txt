# ---- Python: pytest with Debian's /usr/bin/python3 and the build's radgather package ------
find_program(RG_PVPYTHON pvpython)
find_program(RG_PVBATCH pvbatch)
set(rg_pytests "${CMAKE_CURRENT_SOURCE_DIR}")
set(rg_pyenv
  "PYTHONPATH=${RADGATHER_PYTHONPATH}"
  "RG_CLI=$<TARGET_FILE:radgather>"
  "RG_DATA_DIR=${rg_data}"
  "RG_BASELINE_DIR=${rg_baselines}"
  "RG_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "RG_BUILD_DIR=${CMAKE_BINARY_DIR}")
if(RADGATHER_SANITIZE)
  # The instrumented modules load into an uninstrumented interpreter: the ASan runtime must come
  # first (LD_PRELOAD), and libstdc++ with it: the interpreter does not link it, and ASan's
  # __cxa_throw interceptor, resolved at start, would find no real __cxa_throw and abort at the
  # first C++ exception. The interpreter's own blocks still live at exit would all be reported as
  # leaks, so the leak check is off here; the C++ pipeline test (Cxx/) checks the filters' leaks.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
    OUTPUT_VARIABLE rg_asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6
    OUTPUT_VARIABLE rg_stdcxx_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND rg_pyenv "LD_PRELOAD=${rg_asan_runtime}:${rg_stdcxx_runtime}"
    "ASAN_OPTIONS=detect_leaks=0:halt_on_error=1:print_stacktrace=1")
endif()
foreach(t IN ITEMS filters image_compare progress pyvista registry options_surface solution_file)
  add_test(NAME Python.${t}
    COMMAND ${RG_SYSTEM_PYTHON} -m pytest -q -rs -p no:cacheprovider ${rg_pytests}/test_${t}.py)
  set_tests_properties(Python.${t} PROPERTIES ENVIRONMENT "${rg_pyenv}" TIMEOUT 600 LABELS "${rg_labels}")
endforeach()
# pip cannot reach PyPI: pytest skips the pyvista tests and ctest reports them as skipped.
set_tests_properties(Python.pyvista PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED \\[[0-9]+\\].*PyPI")

# ---- ParaView: import in pvpython, the plugin in pvbatch on the Cornell box ----------------
if(RG_PVPYTHON)
  add_test(NAME ParaView.pvpythonImport
    COMMAND ${RG_PVPYTHON} --force-offscreen-rendering ${rg_pytests}/pv_import.py)
  set_tests_properties(ParaView.pvpythonImport PROPERTIES ENVIRONMENT "${rg_pyenv}" TIMEOUT 120
    PASS_REGULAR_EXPRESSION "radgather import ok" LABELS "${rg_labels}")
endif()
if(RG_PVBATCH)
  add_test(NAME ParaView.pvbatchPlugin
    COMMAND ${rg_with_x} 170 ${RG_PVBATCH} ${rg_pytests}/pv_plugin_pipeline.py
            ${RADGATHER_PLUGIN_FILE} ${rg_data}/cornell_box.obj ${rg_baselines}/cornell_nee_64.exr)
  set_tests_properties(ParaView.pvbatchPlugin PROPERTIES ENVIRONMENT "${rg_pyenv}" TIMEOUT 300
    PASS_REGULAR_EXPRESSION "pvbatch pipeline ok" LABELS "${rg_labels}")
endif()
