add_subdirectory(Core)
add_subdirectory(Cli)

# The tests of the program and of its outputs that are not the filters' (those are in
# Filters/RadGather/Testing, VTK's module layout). RG_SYSTEM_PYTHON: see the top-level CMakeLists.
add_test(NAME Python.VtpReadback
  COMMAND ${RG_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/Python/test_vtp_readback.py)
set_tests_properties(Python.VtpReadback PROPERTIES
  ENVIRONMENT "RG_CLI=$<TARGET_FILE:radgather>;RG_DATA_DIR=${PROJECT_SOURCE_DIR}/Data"
  TIMEOUT 300)

# The accuracy study (scripts/study): its metrics with Debian's python; its Mitsuba conventions and
# its quick mode in the Mitsuba venv (skipped, status 75, when PyPI cannot be reached).
add_test(NAME Python.StudyMetrics
  COMMAND ${RG_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/Python/test_study_metrics.py)
set_tests_properties(Python.StudyMetrics PROPERTIES TIMEOUT 120)
foreach(t IN ITEMS mitsuba quick)
  if(t STREQUAL "mitsuba")
    set(name Study.MitsubaConventions)
  else()
    set(name Study.Quick)
  endif()
  add_test(NAME ${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run-in-mitsuba-venv.sh ${CMAKE_BINARY_DIR}
            -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/Python/test_study_${t}.py)
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "RG_CLI=$<TARGET_FILE:radgather>;RG_SOURCE_DIR=${PROJECT_SOURCE_DIR};RG_BUILD_DIR=${CMAKE_BINARY_DIR}"
    SKIP_RETURN_CODE 75
    TIMEOUT 900)
endforeach()

# The README's shell examples, run as written in a fresh shell (the demo, the Python example).
add_test(NAME Readme.examples
  COMMAND ${RG_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/Python/test_readme.py)
set_tests_properties(Readme.examples PROPERTIES
  ENVIRONMENT "RG_SOURCE_DIR=${PROJECT_SOURCE_DIR}" TIMEOUT 1200 RESOURCE_LOCK source_out)

