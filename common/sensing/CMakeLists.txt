# ftwire::sensing — F/T drivers (Net F/T RDT over UDP, push-fed sim), processing pipeline
# (faults, gravity, tare, frame, calibration, filter), calibration fit, collision detector,
# model monitor. No DDS: services/sensing wires it to topics.
ftwire_add_library(sensing
  SOURCES
    src/calibration.cpp
    src/calibration_fit.cpp
    src/calibration_procedure.cpp
    src/collision_detector.cpp
    src/fault_detector.cpp
    src/flags.cpp
    src/frame_transform.cpp
    src/gravity_compensation.cpp
    src/low_pass_filter.cpp
    src/model_monitor.cpp
    src/motion_alignment.cpp
    src/netft_driver.cpp
    src/pipeline.cpp
    src/pipeline_config.cpp
    src/queued_driver.cpp
    src/rdt_protocol.cpp
    src/sequence_tracker.cpp
    src/shape_calibration_fit.cpp
    src/tare.cpp
  DEPS ftwire::geometry ftwire::text Eigen3::Eigen yaml-cpp Threads::Threads
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

# Calibration procedure's shape-fit adapter: only when the rod model library exists.
if(TARGET ftwire_rod)
  # Header-only (rod_model_wrench.hpp).
  add_library(ftwire_sensing_rod INTERFACE)
  add_library(ftwire::sensing_rod ALIAS ftwire_sensing_rod)
  target_link_libraries(ftwire_sensing_rod INTERFACE ftwire::sensing ftwire::rod)
endif()
