# The control experiment in reduced form over the whole system (every service a real process on
# its own DDS domain, kE2eControl = 131): identification, then 3 start/goal pairs, closed and open
# loop, with the simulator's arm noise on (pose_field: 10 mm / 3° per axis, repeatable in the
# pose). Gated on the issue's own targets: the closed loop's mean shape error against the
# simulator's true shape ≤ 6 mm, and the open loop's ≥ 1.8× the closed loop's.
add_test(NAME e2e_experiment_control_quick
  COMMAND ftwire experiment control --pairs 3 --noise on --seed 1 --domain 131
          --max-closed-noise-mm 6 --min-ratio 1.8 --out ${CMAKE_BINARY_DIR}/e2e/experiment-control)
set_tests_properties(e2e_experiment_control_quick PROPERTIES LABELS e2e TIMEOUT 300 RUN_SERIAL TRUE)
