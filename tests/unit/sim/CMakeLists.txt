file(GLOB FTWIRE_SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
ftwire_add_gtest(test_sim
  SOURCES ${FTWIRE_SIM_TESTS}
  DEPS ftwire::sim
  LABELS unit sim
  TIMEOUT 60)
# The gravity-free comparison with common/rod needs ftwire::rod (built by another part).
if(TARGET ftwire::rod)
  target_link_libraries(test_sim PRIVATE ftwire::rod)
  target_compile_definitions(test_sim PRIVATE FTWIRE_SIM_TEST_HAVE_ROD=1)
endif()
