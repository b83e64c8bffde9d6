# ftwire::estimation — shape estimation backends behind one interface (analytic Kirchhoff model
# now, the learned SnCAE decoder later), the WireState flag encoding shared by producers and
# consumers, a latest-value mailbox, the pose–wrench fusion (MAP wire state from the averaged
# wrench and the measured gripper pose), and the evaluation against markers (polyline distance,
# error summary, sample ranges, marker pipeline). No DDS: services/shape_estimation wires it to topics.
# Needs common/rod (weightless and loaded model), which is added after this folder (alphabetical
# order): test the skip list.
if("rod" IN_LIST FTWIRE_SKIP_PARTS)
  return()
endif()
ftwire_add_library(estimation
  SOURCES src/shape_backend.cpp src/analytic_backend.cpp src/wire_state_flags.cpp src/loaded_backend.cpp
    src/polyline_distance.cpp src/error_summary.cpp src/sample_ranges.cpp src/marker_pipeline.cpp
    src/pose_wrench_fusion.cpp src/shape_uncertainty.cpp src/fixed_shape_backend.cpp
  DEPS ftwire::rod ftwire::geometry Eigen3::Eigen Threads::Threads)
