ftwire_add_gtest(test_collision
  SOURCES test_checker.cpp test_scene.cpp
  DEPS ftwire::collision
  LABELS unit collision
  TIMEOUT 60)
