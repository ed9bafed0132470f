# Worst-case search: optimised wind and uncertainty realisations in the nonlinear simulation and in
# the LTV analysis model, the lower bounds beside the IQC upper bounds: every .cpp in this folder.
file(GLOB HALE_WORSTCASE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hale_worstcase ${HALE_WORSTCASE_SOURCES})
target_include_directories(hale_worstcase PUBLIC ${HALE_SOURCE_DIR})
target_link_libraries(hale_worstcase PUBLIC hale_sim hale_iqc hale_common Eigen3::Eigen nlohmann_json::nlohmann_json
                      PRIVATE hale_options OpenMP::OpenMP_CXX yaml-cpp)
