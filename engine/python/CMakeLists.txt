# The `vsnet` Python module: build/python/vsnet/{__init__.py, _vsnet*.so}.
# Built for Debian's interpreter, which has NumPy; another python3 first on
# PATH (pyenv, conda) would give a module that cannot import numpy.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the interpreter the vsnet module is built for")
find_package(Python3 COMPONENTS Interpreter Development NumPy)
find_package(pybind11 CONFIG)
if(NOT Python3_FOUND OR NOT Python3_NumPy_FOUND OR NOT pybind11_FOUND)
  message(STATUS "vsnet Python module: skipped (needs python3-dev, python3-numpy, pybind11-dev)")
  return()
endif()

set(VSNET_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
file(GLOB vsnet_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(vsnet_python ${vsnet_python_sources})
target_link_libraries(vsnet_python PRIVATE vsnet_engine_static)
target_compile_options(vsnet_python PRIVATE -Wall -Wextra)
set_target_properties(vsnet_python PROPERTIES
  OUTPUT_NAME _vsnet
  LIBRARY_OUTPUT_DIRECTORY ${VSNET_PYTHON_DIR}/vsnet)
# the module is useless without the plugins it loads by name
add_dependencies(vsnet_python vsnet_plugins)

# the pure-Python half of the package, copied on every build so edits show
file(GLOB vsnet_python_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vsnet/*.py)
add_custom_target(vsnet_python_files ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${VSNET_PYTHON_DIR}/vsnet
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${vsnet_python_files} ${VSNET_PYTHON_DIR}/vsnet/
  VERBATIM)
add_dependencies(vsnet_python vsnet_python_files)

if(VSNET_BUILD_TESTS)
  # pytest from Debian (python3-pytest); the tests are unittest classes, so
  # `python3 -m unittest discover` runs them too where pytest is missing
  add_test(NAME python_module
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/python
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(python_module PROPERTIES
    ENVIRONMENT "PYTHONPATH=${VSNET_PYTHON_DIR};VSNET_SOURCE_DIR=${CMAKE_SOURCE_DIR};VSNET_BINARY_DIR=${CMAKE_BINARY_DIR}"
    TIMEOUT 900)
endif()
