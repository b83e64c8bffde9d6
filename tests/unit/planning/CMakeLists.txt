# Planning tests need the analytic model (ftwire::rod); skipped while it is not built.
if(TARGET ftwire_rod)
  ftwire_add_gtest(test_planning
    SOURCES test_validity.cpp test_planner.cpp test_loaded_model.cpp test_pose_map.cpp
    DEPS ftwire::planning ftwire_test_support
    LABELS unit planning
    TIMEOUT 60)
endif()
