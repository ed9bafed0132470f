# The finite-horizon IQC analysis library: generic LTV systems, no aircraft code.
find_package(LAPACK REQUIRED)  # dgees (Schur) and dtrsyl (Sylvester) for the Newton solves
file(GLOB HALE_IQC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hale_iqc ${HALE_IQC_SOURCES})
target_include_directories(hale_iqc PUBLIC ${HALE_SOURCE_DIR})
target_link_libraries(hale_iqc PUBLIC hale_common Eigen3::Eigen OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
                      SUNDIALS::cvode_shared PRIVATE hale_options LAPACK::LAPACK yaml-cpp)
