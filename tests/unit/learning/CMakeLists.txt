# ftwire::learning (LibTorch): models learn rod-model shapes, determinism, save/load, bad files,
# the hybrid's zero correction, the marker training loss. Only with FTWIRE_WITH_TORCH.
if(NOT TARGET ftwire_learning)
  return()
endif()
ftwire_add_gtest(test_learning SOURCES test_learning.cpp test_training_loss.cpp test_lambda.cpp
  DEPS ftwire::learning ftwire::estimation ftwire::rod LABELS unit TIMEOUT 120)
