add_library(hale_common error.cpp input_file.cpp interrupt.cpp yaml_access.cpp csv.cpp dispersion.cpp mat_io.cpp ode_solver.cpp
            serial_nvector_ops.cpp)
target_include_directories(hale_common PUBLIC ${HALE_SOURCE_DIR})
# SUNDIALS is public: ode_solver.hpp names N_Vector (the hook for iqc's compiled vector kernels).
target_link_libraries(hale_common PUBLIC Eigen3::Eigen yaml-cpp Boost::boost SUNDIALS::cvode_shared
                      SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared
                      SUNDIALS::sunmatrixdense_shared SUNDIALS::sunnonlinsolfixedpoint_shared
                      PRIVATE hale_options PkgConfig::MATIO)
