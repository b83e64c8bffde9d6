# ftwire::control — the closed-loop controller. Needs common/rod (weightless and loaded model),
# configured after this folder (alphabetical order): test the skip list.
if("rod" IN_LIST FTWIRE_SKIP_PARTS)
  return()
endif()
ftwire_add_library(control
  SOURCES
    src/config.cpp
    src/step_limits.cpp
    src/control_law.cpp
    src/wrench_averager.cpp
    src/safety.cpp
    src/feedback_gate.cpp
    src/motion_jacobian.cpp
    src/task.cpp
    src/open_loop.cpp
    src/controller.cpp
    src/plant.cpp
    src/driver.cpp
    src/runner.cpp
    src/experiment_pairs.cpp
    src/forward_model.cpp
    src/fused_feedback.cpp
    src/bias_tracker.cpp
    src/fusion_config_reader.cpp
    src/pose_command_monitor.cpp
  DEPS ftwire::rod ftwire::estimation ftwire::config ftwire::geometry Eigen3::Eigen)
