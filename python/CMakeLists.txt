# The Python package `imutrack`: a thin layer over tracker/, logs/, calibration/ and replay/ with
# pybind11 (Debian's python3-pybind11) and numpy arrays in and out (IMUTRACK_PYTHON).
# Not in a sanitizer or fuzzing build: the interpreter would have to preload the sanitizers'
# runtime before the module.
if(IMUTRACK_SANITIZE OR IMUTRACK_FUZZ)
  return()
endif()
# Debian's interpreter, not another one earlier on PATH: the module is built for its headers.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

# The package imutrack/ (its __init__.py and the extension, imutrack._core) is laid out in the
# build as it is installed, so that PYTHONPATH=build/python imports the build's.
pybind11_add_module(imutrack_python NO_EXTRAS src/module.cpp src/arrays.cpp)
set_target_properties(imutrack_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/imutrack)
set(python_sources imutrack/__init__.py imutrack/batch.py)
foreach(source IN LISTS python_sources)
  configure_file(${source} ${CMAKE_CURRENT_BINARY_DIR}/${source} COPYONLY)
endforeach()
target_link_libraries(imutrack_python PRIVATE imutrack::tracker imutrack::logs imutrack::bags
                                              imutrack::calibration imutrack::replay)
imutrack_set_warnings(imutrack_python)
# For the Debian package's dependency on this one Python version (cmake/package.cmake).
set(IMUTRACK_PYTHON_VERSION ${Python_VERSION} PARENT_SCOPE)
# Where Debian's python3 looks for a package's modules: PREFIX/lib/python3/dist-packages.
install(TARGETS imutrack_python
        LIBRARY DESTINATION lib/python3/dist-packages/imutrack COMPONENT python)
install(FILES ${python_sources} DESTINATION lib/python3/dist-packages/imutrack COMPONENT python)

if(IMUTRACK_BUILD_TESTS)
  add_test(NAME Python.PytestSuite
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(Python.PytestSuite PROPERTIES LABELS python ENVIRONMENT
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};IMUTRACK_SOURCE_DIR=${PROJECT_SOURCE_DIR};IMUTRACK_BINARY=$<TARGET_FILE:imutrack>")
endif()
