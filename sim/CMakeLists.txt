# Equations of motion, trim, CVODE integration and scenarios: every .cpp in this folder.
file(GLOB HALE_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hale_sim ${HALE_SIM_SOURCES})
target_include_directories(hale_sim PUBLIC ${HALE_SOURCE_DIR})
target_link_libraries(hale_sim PUBLIC hale_models hale_fcs SUNDIALS::cvode_shared SUNDIALS::arkode_shared
                      SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared
                      SUNDIALS::sunmatrixdense_shared SUNDIALS::sunnonlinsolfixedpoint_shared
                      nlohmann_json::nlohmann_json
                      PRIVATE hale_options)
