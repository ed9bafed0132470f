# Every cmd_<verb>.cpp registers its verb; the executable links the libraries that exist.
file(GLOB HALE_VERB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
file(GLOB HALE_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/study/*.cpp)
# What the verbs share with the Python module (python/): the requests of the verbs.
file(GLOB HALE_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
set(HALE_SHARED_SOURCES options.cpp takeoff_binding.cpp search_space.cpp ${HALE_APP_SOURCES} ${HALE_STUDY_SOURCES})
# hale_app: the shared sources as one static library, linked by the executable and by the Python
# module (python/).
add_library(hale_app STATIC ${HALE_SHARED_SOURCES})
target_include_directories(hale_app PUBLIC ${HALE_SOURCE_DIR})
target_link_libraries(hale_app PRIVATE hale_options)
target_link_libraries(hale_app PUBLIC hale_common Boost::program_options nlohmann_json::nlohmann_json
                                      SUNDIALS::cvode_shared)
target_compile_definitions(hale_app PRIVATE HALE_VERSION="${PROJECT_VERSION}"
                                            HALE_SCRIPTS_DIR="${CMAKE_SOURCE_DIR}/scripts")
foreach(lib hale_models hale_fcs hale_sim hale_iqc hale_linearize hale_montecarlo hale_worstcase)
  if(TARGET ${lib})
    target_link_libraries(hale_app PUBLIC ${lib})
  endif()
endforeach()

add_executable(hale main.cpp ${HALE_VERB_SOURCES})
target_link_libraries(hale PRIVATE hale_options hale_app)
target_compile_definitions(hale PRIVATE HALE_VERSION="${PROJECT_VERSION}")
set_target_properties(hale PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# hale study calls the plotting script of the source tree.
target_compile_definitions(hale PRIVATE HALE_SCRIPTS_DIR="${CMAKE_SOURCE_DIR}/scripts")

# hale-mpi: `hale mc` across MPI ranks (optional build, HALE_WITH_MPI).
if(HALE_WITH_MPI)
  add_executable(hale-mpi mpi/hale_mpi_main.cpp options.cpp takeoff_binding.cpp)
  target_include_directories(hale-mpi PRIVATE ${HALE_SOURCE_DIR})
  target_link_libraries(hale-mpi PRIVATE hale_options hale_common hale_montecarlo_mpi hale_sim
                                         hale_fcs hale_models Boost::program_options
                                         nlohmann_json::nlohmann_json)
  set_target_properties(hale-mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()
