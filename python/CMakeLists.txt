# The Python module `hale` (docs/python.md): pybind11 bindings over the libraries, built into
# <build>/python so that `PYTHONPATH=<build>/python python3 -c "import hale"` works.
# A sanitizer runtime must be the first library of the process: not so inside python3.
if(HALE_SANITIZE OR HALE_TSAN)
  message(STATUS "hale Python module: not built with sanitizers")
  return()
endif()
# The Debian interpreter unless told otherwise: pybind11-dev and python3-numpy are built for it.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 REQUIRED CONFIG)

# NO_EXTRAS: no LTO, no stripping; the module runs the very code the `hale` executable links.
pybind11_add_module(hale_python MODULE NO_EXTRAS module.cpp convert.cpp bind_sim.cpp bind_mc.cpp bind_linear.cpp
                    bind_iqc.cpp bind_study.cpp)
target_link_libraries(hale_python PRIVATE hale_options hale_app)
target_compile_definitions(hale_python PRIVATE HALE_VERSION="${PROJECT_VERSION}")
set_target_properties(hale_python PROPERTIES OUTPUT_NAME hale LIBRARY_OUTPUT_DIRECTORY
                                             ${CMAKE_BINARY_DIR}/python)

if(HALE_BUILD_TESTS)
  # pytest from the Debian interpreter; the verbs' outputs are the second method of every test.
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${HALE_SOURCE_DIR}/tests/python
           WORKING_DIRECTORY ${HALE_SOURCE_DIR})
  set_tests_properties(python.pytest PROPERTIES
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;HALE_EXE=${CMAKE_BINARY_DIR}/bin/hale"
                       TIMEOUT 300)
endif()
