# One GoogleTest executable per module folder under tests/; ctest runs them all.
# OpenMPI does not free all it allocates at MPI_Finalize (in its dlopened components too, so a
# suppression by library name cannot catch it): the MPI tests of the sanitizer build check
# addresses and undefined behaviour but not leaks. The same engine code runs leak-checked in the
# OpenMP tests.
set(HALE_MPI_TEST_ASAN "")
if(HALE_SANITIZE)
  set(HALE_MPI_TEST_ASAN ";ASAN_OPTIONS=detect_leaks=0")
endif()

function(hale_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE hale_options ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE HALE_SOURCE_DIR="${HALE_SOURCE_DIR}"
                                             HALE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${HALE_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "HALE_EXE=${CMAKE_BINARY_DIR}/bin/hale")
endfunction()

foreach(module common models fcs sim iqc linearize montecarlo worstcase cli study)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# The module dependency rule of docs/architecture.md, checked on every test run.
add_test(NAME architecture.one_way_dependencies
         COMMAND ${HALE_SOURCE_DIR}/scripts/check-dependencies.sh ${HALE_SOURCE_DIR})
# The configured style (.clang-format) on every C++ source, checked on every test run.
add_test(NAME style.clang_format COMMAND ${HALE_SOURCE_DIR}/scripts/check-format.sh ${HALE_SOURCE_DIR})
