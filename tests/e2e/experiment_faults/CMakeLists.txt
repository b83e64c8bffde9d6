# Faults never move the arm (issue 17), reduced: one SIGKILL per service kind during a task over
# the whole system (every service a real process on its own DDS domain, kE2eFaults = 175) —
# ftwire-sensing during a GOTO, ftwire-arm during a TRACK, ftwire-shape, ftwire-identify and
# ftwire-plan. Gated on the issue's targets: the arm held within 100 ms of the kill of what it
# depends on (its feedback, itself) with 0 commands after the feedback stopped and a clear reason
# (STOPPED `stale: …`, the simulator's `halted: …`); the other kills do not stop the task; every
# service recovers after its restart (identify with its persisted parameters) and the arm
# resumes on a new request.
add_test(NAME e2e_experiment_faults_quick
  COMMAND ftwire experiment faults --quick --seeds 1 --seed 1 --domain 175 --poses 6
          --out ${CMAKE_BINARY_DIR}/e2e/experiment-faults)
set_tests_properties(e2e_experiment_faults_quick PROPERTIES LABELS e2e TIMEOUT 400 RUN_SERIAL TRUE)
