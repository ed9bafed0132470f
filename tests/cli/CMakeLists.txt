if(NOT TARGET hale_sim)
  return()
endif()
file(GLOB HALE_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
hale_add_test(test_cli SOURCES ${HALE_CLI_TESTS} LIBS hale_common)
add_dependencies(test_cli hale)

if(TARGET hale-mpi)
  add_test(NAME cli.hale_mpi_matches_hale_mc
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hale_mpi_matches_hale_mc.sh
                   $<TARGET_FILE:hale> $<TARGET_FILE:hale-mpi> ${MPIEXEC_EXECUTABLE}
                   ${HALE_SOURCE_DIR}/data/campaigns/takeoff.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/hale_mpi_matches_hale_mc)
  set_tests_properties(cli.hale_mpi_matches_hale_mc PROPERTIES
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1${HALE_MPI_TEST_ASAN}"
                       TIMEOUT 300)
endif()
