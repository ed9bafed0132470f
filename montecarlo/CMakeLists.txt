# Monte-Carlo campaigns: dispersions, seeding, OpenMP execution, journal, statistics.
add_library(hale_montecarlo
  campaign.cpp command.cpp engine.cpp journal.cpp progress.cpp
  record.cpp run_status.cpp sampling.cpp statistics.cpp summary.cpp)
target_include_directories(hale_montecarlo PUBLIC ${HALE_SOURCE_DIR})
target_link_libraries(hale_montecarlo
  PUBLIC hale_common OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json Boost::program_options
  PRIVATE hale_options)

# Across nodes: the same campaign split over MPI ranks (optional, needs OpenMPI or another MPI).
if(HALE_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_library(hale_montecarlo_mpi mpi_campaign.cpp)
  target_link_libraries(hale_montecarlo_mpi PUBLIC hale_montecarlo MPI::MPI_CXX PRIVATE hale_options)
endif()
