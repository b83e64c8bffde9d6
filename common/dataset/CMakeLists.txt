# ftwire::dataset — recordings in the shared/data layout (samples.csv + meta.json): the row
# layout, the row assembly from what is on the bus (latest wire state, arm state, shape, raw
# wrench at each marker frame), the flushed CSV writer and meta.json. No DDS and no simulator:
# `ftwire record` feeds it from DDS, `ftwire dataset` (common/sim dataset_walk.hpp) from the
# in-process simulator. Needs ftwire::estimation (marker pipeline), added after this folder.
if("estimation" IN_LIST FTWIRE_SKIP_PARTS OR "rod" IN_LIST FTWIRE_SKIP_PARTS)
  return()
endif()
ftwire_add_library(dataset
  SOURCES src/row_layout.cpp src/row_assembler.cpp src/csv_writer.cpp src/meta.cpp
  DEPS ftwire::estimation ftwire::geometry Eigen3::Eigen nlohmann_json::nlohmann_json)
target_include_directories(ftwire_dataset PRIVATE ${CMAKE_BINARY_DIR}/generated)
