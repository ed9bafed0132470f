# One Google Benchmark program per bench_<name>.cpp; each links every module library that exists.
file(GLOB HALE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${HALE_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE hale_options hale_common benchmark::benchmark)
  foreach(lib hale_models hale_fcs hale_sim hale_iqc hale_linearize hale_montecarlo hale_worstcase)
    if(TARGET ${lib})
      target_link_libraries(${name} PRIVATE ${lib})
    endif()
  endforeach()
  target_compile_definitions(${name} PRIVATE HALE_SOURCE_DIR="${HALE_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()

# The campaign benchmark runs the real takeoff binding of `hale mc`.
if(TARGET bench_campaign)
  target_sources(bench_campaign PRIVATE ${HALE_SOURCE_DIR}/cli/takeoff_binding.cpp)
  target_link_libraries(bench_campaign PRIVATE nlohmann_json::nlohmann_json)
endif()

# The worst-case benchmark reads the campaign as `hale study` does.
if(TARGET bench_worstcase)
  target_sources(bench_worstcase PRIVATE ${HALE_SOURCE_DIR}/cli/takeoff_binding.cpp ${HALE_SOURCE_DIR}/cli/search_space.cpp)
  target_link_libraries(bench_worstcase PRIVATE nlohmann_json::nlohmann_json)
endif()
