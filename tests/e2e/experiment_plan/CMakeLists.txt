# The narrow-passage experiment in reduced form (kE2ePlan = 132): 1 closed-loop and 1 open-loop
# trial, each a fresh system (simulator with the scene's posts and pose_field arm noise, sensing,
# shape, arm, plan with the gravity-loaded model), planned by ftwire-plan and executed by
# ftwire-arm. Passes only if ftwire-plan returned a plan and the closed-loop execution raised no
# collision Event from the simulator (--min-success 1.0, the issue's success rule); reaching the
# goal and the shape error along the path are reported in results.json, not gated.
add_test(NAME e2e_experiment_plan_quick
  COMMAND ftwire experiment plan --trials 1 --seed 1 --domain 132 --min-success 1.0
          --scene ${CMAKE_SOURCE_DIR}/deploy/scenes/narrow_passage.yaml
          --out ${CMAKE_BINARY_DIR}/e2e/experiment-plan)
set_tests_properties(e2e_experiment_plan_quick PROPERTIES LABELS e2e TIMEOUT 300 RUN_SERIAL TRUE)
