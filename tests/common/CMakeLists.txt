hale_add_test(test_common SOURCES yaml_access_test.cpp csv_test.cpp threads_test.cpp output_file_test.cpp
                                  input_file_test.cpp mat_reader_test.cpp ode_solver_test.cpp serial_nvector_ops_test.cpp
                                  interrupt_test.cpp interpolation_test.cpp LIBS hale_common PkgConfig::MATIO)
