# ftwire::learning — learned shape models in LibTorch (FC-NN, D-CNN, SnCAE, the physics-residual
# hybrid), their training, model files and the learned shape backend. LibTorch is included by
# src/model.cpp only (public headers are LibTorch-free). Not built without FTWIRE_WITH_TORCH (the
# `no-torch` preset): the CLI then reports the learned backend as unavailable.
# Needs estimation (added before this folder), rod and sensing (added after it): test the skip list.
if(NOT FTWIRE_WITH_TORCH OR NOT TARGET ftwire_estimation OR "sensing" IN_LIST FTWIRE_SKIP_PARTS
   OR "rod" IN_LIST FTWIRE_SKIP_PARTS)
  return()
endif()
ftwire_add_library(learning
  SOURCES src/model.cpp src/learned_backend.cpp src/training_data.cpp src/training_loss.cpp src/goal_encoder.cpp
    src/rotation_6d.cpp src/pose_model.cpp
  DEPS ftwire::estimation ftwire::sensing ftwire::rod nlohmann_json::nlohmann_json
  PRIVATE_DEPS ${TORCH_LIBRARIES})
# LibTorch's headers as system headers (its code does not pass the project's warnings).
target_include_directories(ftwire_learning SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
