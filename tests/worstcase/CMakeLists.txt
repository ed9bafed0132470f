if(NOT TARGET hale_worstcase)
  return()
endif()
file(GLOB HALE_WORSTCASE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
hale_add_test(test_worstcase SOURCES ${HALE_WORSTCASE_TESTS} LIBS hale_worstcase)
add_dependencies(test_worstcase hale)  # the replay test runs `hale sim`
