# The docker-compose deployment end to end (tests/e2e/compose/e2e_compose.sh): image build
# (cached between runs), `docker-compose up`, health of the six services, identify → goto →
# plan → track from this build's `ftwire`, the arm loop without the planner, plan restarted and
# crashed, SIGTERM shutdown, `down -v`. Skipped (exit 77) where no Docker engine can run.
# The image (tag ftwire:ci, never the users' ftwire:latest) is docker/Dockerfile.prebuilt from
# this build tree's binaries (`cmake --install`, staged in a temporary context): no compile in
# the image, so the test runs after the build of the same workflow. Cold it builds the base
# image if missing (about 3 min) and the runtime layer (under a minute); then about 3 min.
# The users' multi-stage docker/Dockerfile: `e2e_compose.sh … --full-build` (25–45 min cold).
file(STRINGS ${CMAKE_SOURCE_DIR}/tests/support/include/ftwire/test/domains.hpp _compose_domain_line
     REGEX "kE2eCompose = [0-9]+")
string(REGEX REPLACE ".*kE2eCompose = ([0-9]+).*" "\\1" _compose_domain "${_compose_domain_line}")
if(NOT _compose_domain MATCHES "^[0-9]+$")
  message(FATAL_ERROR "tests/e2e/compose: kE2eCompose not found in ftwire/test/domains.hpp")
endif()
add_test(NAME e2e_compose
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e_compose.sh --source-dir ${CMAKE_SOURCE_DIR}
          --cli $<TARGET_FILE:ftwire> --domain ${_compose_domain} --out ${CMAKE_BINARY_DIR}/e2e/compose
          --build-dir ${CMAKE_BINARY_DIR} --cmake ${CMAKE_COMMAND})
set_tests_properties(e2e_compose PROPERTIES LABELS "e2e;deploy" TIMEOUT 1200 RUN_SERIAL TRUE
                                            SKIP_RETURN_CODE 77)
