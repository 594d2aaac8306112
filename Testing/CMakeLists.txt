add_subdirectory(Core)

# Python tests run with Debian's /usr/bin/python3, which sees ParaView's vtkmodules.
set(RG_SYSTEM_PYTHON /usr/bin/python3 CACHE FILEPATH "Python that sees ParaView's vtkmodules")
add_test(NAME Python.VtpReadback
  COMMAND ${RG_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/Python/test_vtp_readback.py)
set_tests_properties(Python.VtpReadback PROPERTIES
  ENVIRONMENT "RG_CLI=$<TARGET_FILE:radgather>;RG_DATA_DIR=${PROJECT_SOURCE_DIR}/Data"
  TIMEOUT 300)

if(RADGATHER_BUILD_FILTERS)
  add_subdirectory(Filters)
endif()
