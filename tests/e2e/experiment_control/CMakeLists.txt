# The control experiment in reduced form over the whole system (every service a real process on
# its own DDS domain, kE2eControl = 131): identification, then 3 start/goal pairs, closed and open
# loop, arm noise off. Passes only if the closed loop's mean shape error against the simulator's
# true shape is below 15 mm and strictly below the open loop's (ratio > 1): the closed loop must
# remove the model error (identified parameters, no gravity in the model) that the open loop
# keeps. With the simulator's arm noise on, neither holds (one noise draw per command dominates;
# see services/cli/commands/experiment_control.cpp), so the reduced run gates the noise-free pair.
add_test(NAME e2e_experiment_control_quick
  COMMAND ftwire experiment control --pairs 3 --noise off --seed 1 --domain 131
          --max-closed-noise-mm 15 --min-ratio 1.0 --out ${CMAKE_BINARY_DIR}/e2e/experiment-control)
set_tests_properties(e2e_experiment_control_quick PROPERTIES LABELS e2e TIMEOUT 300 RUN_SERIAL TRUE)
