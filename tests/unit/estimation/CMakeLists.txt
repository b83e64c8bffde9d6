if(NOT TARGET ftwire_estimation)
  return()
endif()
ftwire_add_gtest(test_estimation SOURCES test_estimation.cpp test_loaded_backend.cpp
  DEPS ftwire::estimation ftwire::sim Threads::Threads LABELS unit TIMEOUT 60)
# The shape error metric of `ftwire estimate`, the marker pipeline and the shape-space
# calibration fit (needs the rod adapter of common/sensing).
if(TARGET ftwire_sensing_rod)
  ftwire_add_gtest(test_shape_evaluation SOURCES test_shape_evaluation.cpp test_marker_pipeline.cpp
    DEPS ftwire::estimation ftwire::sensing_rod LABELS unit TIMEOUT 60)
endif()
# Per-point shape uncertainty against the spread over noisy simulated samples.
if(TARGET ftwire_sim_recording)
  ftwire_add_gtest(test_shape_uncertainty SOURCES test_shape_uncertainty.cpp
    DEPS ftwire::estimation ftwire::sim_recording LABELS unit TIMEOUT 60)
endif()
# WireState.flags: the IDL's comments, INVALID_MASK, the code's mask and the README agree.
ftwire_add_gtest(test_wire_flags_doc SOURCES test_wire_flags_doc.cpp
  DEPS ftwire::estimation ftwire::msgs LABELS unit TIMEOUT 30)
ftwire_sanitizer_regex_warning(test_wire_flags_doc)
