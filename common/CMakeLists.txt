add_library(hale_common error.cpp input_file.cpp yaml_access.cpp csv.cpp mat_io.cpp)
target_include_directories(hale_common PUBLIC ${HALE_SOURCE_DIR})
target_link_libraries(hale_common PUBLIC Eigen3::Eigen yaml-cpp Boost::boost PRIVATE hale_options PkgConfig::MATIO)
