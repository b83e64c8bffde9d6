if(NOT TARGET ftwire_dataset OR NOT TARGET ftwire_sensing)
  return()
endif()
# Row layout, row assembly, the flushed CSV writer (read back by the sensing CSV reader, torn rows
# refused) and meta.json.
ftwire_add_gtest(test_dataset SOURCES test_dataset.cpp
  DEPS ftwire::dataset ftwire::sensing ftwire::rod nlohmann_json::nlohmann_json LABELS unit TIMEOUT 60)
# Simulated datasets (sim/dataset_walk.hpp): read back, markers on the true shape, determinism.
if(TARGET ftwire_sim_dataset)
  ftwire_add_gtest(test_sim_dataset SOURCES test_sim_dataset.cpp
    DEPS ftwire::sim_dataset ftwire::sensing ftwire::rod LABELS unit TIMEOUT 120)
endif()
