if(NOT TARGET hale_montecarlo)
  return()
endif()
add_library(hale_mc_synthetic STATIC synthetic_takeoff.cpp)
target_link_libraries(hale_mc_synthetic PUBLIC hale_montecarlo PRIVATE hale_options)

# The campaign as a process, for the kill -9 and Ctrl-C tests.
add_executable(mc_synthetic_campaign synthetic_campaign_main.cpp)
target_link_libraries(mc_synthetic_campaign PRIVATE hale_options hale_mc_synthetic)

file(GLOB HALE_MONTECARLO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
hale_add_test(test_montecarlo SOURCES ${HALE_MONTECARLO_TESTS} LIBS hale_mc_synthetic)
target_compile_definitions(test_montecarlo PRIVATE
                           MC_SYNTHETIC_EXE="$<TARGET_FILE:mc_synthetic_campaign>")
add_dependencies(test_montecarlo mc_synthetic_campaign)
# resume_fingerprint_test.cpp: `hale mc` (and `hale-mpi`) resumed on a copy of the shipped data.
if(TARGET hale)
  add_dependencies(test_montecarlo hale)
endif()
if(TARGET hale-mpi)
  add_dependencies(test_montecarlo hale-mpi)
  target_compile_definitions(test_montecarlo PRIVATE HALE_MPI_EXE="$<TARGET_FILE:hale-mpi>"
                                                     HALE_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

if(HALE_WITH_MPI)
  add_executable(mc_synthetic_campaign_mpi synthetic_campaign_mpi_main.cpp)
  target_link_libraries(mc_synthetic_campaign_mpi PRIVATE hale_options hale_mc_synthetic
                                                          hale_montecarlo_mpi)
  add_test(NAME montecarlo.mpi_matches_openmp
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_matches_openmp.sh
                   $<TARGET_FILE:mc_synthetic_campaign> $<TARGET_FILE:mc_synthetic_campaign_mpi>
                   ${MPIEXEC_EXECUTABLE} ${HALE_SOURCE_DIR}/data/campaigns/takeoff.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/mpi_matches_openmp
           WORKING_DIRECTORY ${HALE_SOURCE_DIR})
  set_tests_properties(montecarlo.mpi_matches_openmp PROPERTIES
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1${HALE_MPI_TEST_ASAN}"
                       TIMEOUT 300)
endif()
