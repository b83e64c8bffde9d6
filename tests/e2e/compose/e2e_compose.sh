#!/usr/bin/env bash
# e2e_compose: the docker-compose deployment end to end, driven from the host's `ftwire` CLI.
#
#   1. a Docker engine: the running one, else `dockerd` started here (and stopped at the end);
#      none can run (not installed, not root, the daemon does not come up) → exit 77 (skipped);
#   2. the base image (docker/base-image.sh, only when missing) and the project image: by default
#      from the binaries of the already built BUILD_DIR (docker/stage-prebuilt.sh into a temporary
#      context outside the source tree, then docker/Dockerfile.prebuilt, tag ftwire:ci: seconds,
#      no compile); with --full-build the multi-stage docker/Dockerfile users build (compiles in
#      the image, tag ftwire:latest); layer cache kept between runs;
#   3. `docker-compose up -d` of deploy/docker-compose.yml on the test's DDS domain, loopback
#      only (FTWIRE_DDS_PROFILE=localhost, discovery server on 127.0.0.1), waits until the seven
#      containers are healthy and `ftwire status` on the host lists the six services "ok";
#   4. identify → goto → plan → track from the host CLI; identify's state file is in its volume;
#   5. kills the plan container: the five others stay ok, `ftwire plan` finds no planner,
#      `goto` still succeeds; starts plan again, plans and tracks again;
#   6. crashes plan's process: the restart policy brings it back healthy;
#   7. `docker-compose stop` (SIGTERM): every service exits 0; `down -v` removes containers and
#      the state volume.
#
# usage: e2e_compose.sh --source-dir DIR --cli FTWIRE --domain N --out DIR
#                       (--build-dir DIR [--cmake CMAKE] | --full-build) [--keep] [--no-build]
#   --build-dir  the CMake build tree whose installed binaries go into the image (the ctest
#                passes its own build tree); --cmake: the cmake that installs it (default cmake)
#   --full-build build docker/Dockerfile (the compile inside the image) instead: 25–45 min cold
#   --keep       leave the composed system running at the end (debugging)
#   --no-build   use the existing image as it is, even if the sources changed (debugging; the
#                ctest never passes it)
# Environment: FTWIRE_E2E_IMAGE (default ftwire:ci, with --full-build ftwire:latest),
#   FTWIRE_E2E_BASE (default debian:12), FTWIRE_E2E_JOBS (compile jobs of --full-build, default 2).
# Exit: 0 passed, 1 failed (the line before says which step), 77 skipped (no Docker engine).
set -euo pipefail

src="" cli="" domain="" out="" keep=0 build=1 full=0 build_dir="" cmake_cmd="cmake"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --source-dir) src="$2"; shift 2 ;;
    --cli) cli="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    --no-build) build=0; shift ;;
    --full-build) full=1; shift ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    --cmake) cmake_cmd="$2"; shift 2 ;;
    *) echo "e2e_compose: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[[ -n "$src" && -n "$cli" && -n "$domain" && -n "$out" ]] || {
  echo "e2e_compose: usage: e2e_compose.sh --source-dir DIR --cli FTWIRE --domain N --out DIR" >&2
  exit 2
}
src="$(cd "$src" && pwd)"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
[[ -x "$cli" ]] || { echo "e2e_compose: CLI '$cli' not found" >&2; exit 1; }
if [[ "$full" == 0 && "$build" == 1 ]]; then
  [[ -n "$build_dir" ]] || { echo "e2e_compose: --build-dir DIR (binaries for the image) or --full-build needed" >&2; exit 2; }
  [[ -f "$build_dir/CMakeCache.txt" ]] || { echo "e2e_compose: --build-dir '$build_dir' is not a CMake build tree" >&2; exit 1; }
fi

if [[ "$full" == 1 ]]; then image="${FTWIRE_E2E_IMAGE:-ftwire:latest}"; else image="${FTWIRE_E2E_IMAGE:-ftwire:ci}"; fi
base="${FTWIRE_E2E_BASE:-debian:12}"
jobs="${FTWIRE_E2E_JOBS:-2}"
project="ftwire-e2e-$domain"
ds_port=$((11811 + domain))  # not 11811: a deployment of this host may use that one
ds="127.0.0.1:$ds_port"
profile="$src/deploy/dds/profiles-localhost.xml"
compose_file="$src/deploy/docker-compose.yml"
services=(ftwire-sim ftwire-sensing ftwire-shape ftwire-identify ftwire-plan ftwire-arm)
t_start=$SECONDS
context=""  # the staged build context of the prebuilt image (a temporary directory)

say() { printf '[e2e_compose %4ds] %s\n' "$((SECONDS - t_start))" "$*"; }
fail() { say "FAIL: $*"; exit 1; }
skip() { say "SKIPPED: $*"; exit 77; }

# ------------------------------------------------------------------ 1. engine
command -v docker >/dev/null || skip "docker is not installed (bash deploy/install-deps.sh)"
if command -v docker-compose >/dev/null; then
  compose_cmd=(docker-compose)
elif docker compose version >/dev/null 2>&1; then
  compose_cmd=(docker compose)
else
  skip "neither docker-compose nor 'docker compose' is installed"
fi
dockerd_pid=""
started_engine=0
if ! docker info >/dev/null 2>&1; then
  [[ "$(id -u)" == 0 ]] || skip "no Docker engine answers and starting dockerd needs root"
  command -v dockerd >/dev/null || skip "no Docker engine answers and dockerd is not installed"
  say "no Docker engine answers: starting dockerd (log $out/dockerd.log)"
  dockerd >"$out/dockerd.log" 2>&1 &
  dockerd_pid=$!
  started_engine=1
  for _ in $(seq 60); do
    docker info >/dev/null 2>&1 && break
    kill -0 "$dockerd_pid" 2>/dev/null || break
    sleep 1
  done
  if ! docker info >/dev/null 2>&1; then
    tail -n 3 "$out/dockerd.log" || true
    kill -TERM "$dockerd_pid" 2>/dev/null || true
    wait "$dockerd_pid" 2>/dev/null || true
    skip "dockerd does not come up here (log above)"
  fi
fi
# A daemon that answers but cannot run a container (no privileges, no cgroups) is "no engine"
# too; it is checked after the image exists (see below), with the base image.

compose() {
  FTWIRE_IMAGE="$image" FTWIRE_DOMAIN="$domain" FTWIRE_DDS_PROFILE=localhost \
    FTWIRE_DISCOVERY_ADDRESS=127.0.0.1 FTWIRE_DISCOVERY_PORT="$ds_port" FTWIRE_DISCOVERY_SERVER="$ds" \
    "${compose_cmd[@]}" -p "$project" -f "$compose_file" "$@"
}
# The host CLI on the composed system's domain, through its discovery server, loopback only.
ftw() { "$cli" "$@" --domain "$domain" --discovery-server "$ds" --profiles "$profile"; }

cleanup() {
  local rc=$?
  set +e
  [[ -n "$context" ]] && rm -rf "$context"
  if [[ -n "${compose_up:-}" ]]; then
    compose logs --no-color --timestamps >"$out/compose.log" 2>&1
    if [[ "$keep" == 1 && "$rc" == 0 ]]; then
      say "--keep: the composed system is still up (project $project)"
    else
      compose down -v --remove-orphans --timeout 15 >>"$out/compose-down.log" 2>&1
    fi
  fi
  if [[ "$started_engine" == 1 && ! ("$keep" == 1 && "$rc" == 0) ]]; then
    say "stopping the dockerd started here (pid $dockerd_pid)"
    kill -TERM "$dockerd_pid" 2>/dev/null
    for _ in $(seq 30); do kill -0 "$dockerd_pid" 2>/dev/null || break; sleep 1; done
  fi
  [[ "$rc" == 0 ]] && say "PASSED in $((SECONDS - t_start)) s"
  [[ "$rc" == 1 && -f "$out/compose.log" ]] && say "container logs: $out/compose.log"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# ------------------------------------------------------------------ 2. images
t=$SECONDS
if ! bash "$src/docker/base-image.sh" "$base" >"$out/base-image.log" 2>&1; then
  cat "$out/base-image.log"
  fail "base image $base"
fi
say "base image $base: $(tail -n 1 "$out/base-image.log" | sed 's/^base-image.sh: //') ($((SECONDS - t)) s)"
if ! docker run --rm --network host "$base" true >"$out/engine-check.log" 2>&1; then
  cat "$out/engine-check.log"
  skip "the Docker engine cannot run a container here (above)"
fi
t=$SECONDS
if [[ "$build" == 0 ]]; then
  docker image inspect "$image" >/dev/null 2>&1 || fail "--no-build: no image $image"
  say "--no-build: using $image as it is ($(docker image inspect -f '{{.Created}}' "$image"))"
elif [[ "$full" == 1 ]]; then
  say "building $image (docker/Dockerfile, the compile in the image; log $out/image-build.log)"
  if ! docker build -f "$src/docker/Dockerfile" --build-arg BASE="$base" --build-arg JOBS="$jobs" \
    -t "$image" "$src" >"$out/image-build.log" 2>&1; then
    tail -n 30 "$out/image-build.log"
    fail "docker build (log $out/image-build.log)"
  fi
else
  # The binaries of the build tree, staged outside the source tree (its .dockerignore does not
  # apply there): a context of about 12 MB.
  context="$(mktemp -d "${TMPDIR:-/tmp}/ftwire-e2e-context.XXXXXX")"
  if ! bash "$src/docker/stage-prebuilt.sh" "$build_dir" "$context" --cmake "$cmake_cmd" >"$out/image-stage.log" 2>&1; then
    cat "$out/image-stage.log"
    fail "staging the binaries of $build_dir (docker/stage-prebuilt.sh)"
  fi
  say "$(tail -n 1 "$out/image-stage.log" | sed 's/^stage-prebuilt.sh: //') ($((SECONDS - t)) s)"
  say "building $image (docker/Dockerfile.prebuilt, log $out/image-build.log)"
  if ! docker build -f "$context/Dockerfile.prebuilt" --build-arg BASE="$base" \
    -t "$image" "$context" >"$out/image-build.log" 2>&1; then
    tail -n 30 "$out/image-build.log"
    fail "docker build -f docker/Dockerfile.prebuilt (log $out/image-build.log)"
  fi
  rm -rf "$context"
  context=""
fi
if [[ "$build" == 1 ]]; then
  cached=$(grep -c "Using cache\|CACHED" "$out/image-build.log" || true)
  size=$(docker image inspect -f '{{.Size}}' "$image" | awk '{printf "%.0f MB", $1 / 1e6}')
  say "image $image built in $((SECONDS - t)) s ($cached cached steps), $size"
fi

# ------------------------------------------------------------------ 3. up, health
compose down -v --remove-orphans --timeout 5 >"$out/compose-down.log" 2>&1 || true  # a previous run's leftovers
t=$SECONDS
compose_up=1
compose up -d --no-build >"$out/compose-up.log" 2>&1 || { cat "$out/compose-up.log"; fail "docker-compose up"; }

# Prints "name health" for every container of the project.
container_health() {
  local id
  for id in $(compose ps -a -q); do
    docker inspect -f '{{.Name}} {{if .State.Health}}{{.State.Health.Status}}{{else}}{{.State.Status}}{{end}}' "$id"
  done
}
wait_healthy() {  # wait_healthy N TIMEOUT: N containers, all healthy
  local n="$1" limit="$2" t0=$SECONDS states
  while true; do
    states="$(container_health)"
    if [[ "$(grep -c ' healthy$' <<<"$states")" == "$n" ]]; then return 0; fi
    if ((SECONDS - t0 > limit)); then
      echo "$states"
      return 1
    fi
    sleep 2
  done
}
wait_healthy 7 240 || fail "seven healthy containers within 240 s (states above)"
say "7 containers healthy ($((SECONDS - t)) s after up)"

# What the host's `ftwire status` sees: "service state" a line. A service serves in state ok or
# degraded (running, with an error reported since it started, e.g. a stale sensor sample).
status_seen() {
  ftw status --json --wait 3 2>"$out/status.err" |
    grep -o '"service":"[^"]*","host":"[^"]*","pid":[0-9]*,"state":"[a-z?]*"' |
    sed 's/"service":"\([^"]*\)".*"state":"\([^"]*\)"/\1 \2/' | sort -u || true
}
expect_status() {  # expect_status SERVICE... : exactly these services serve (retried a few times)
  local want got seen
  want="$(printf '%s\n' "$@" | sort -u)"
  for _ in 1 2 3 4 5; do
    seen="$(status_seen)"
    got="$(awk '$2 == "ok" || $2 == "degraded" { print $1 }' <<<"$seen" | sort -u)"
    [[ "$got" == "$want" ]] && return 0
    sleep 2
  done
  echo "expected ok or degraded: $(tr '\n' ' ' <<<"$want")"
  echo "seen:                    $(tr '\n' ' ' <<<"$seen")"
  return 1
}
expect_status "${services[@]}" || fail "ftwire status on the host: six services ok"
say "ftwire status (host): $(status_seen | tr '\n' ' ')"

# ------------------------------------------------------------------ 4. identify → goto → plan → track
step() {  # step NAME COMMAND...: runs the command (output in $out/NAME.log), fails the test on error
  local name="$1" t0=$SECONDS
  shift
  if ! "$@" >"$out/$name.log" 2>&1; then
    tail -n 15 "$out/$name.log"
    fail "$name (log $out/$name.log)"
  fi
  say "$name: $(grep -v '^\(accepted\|running\)' "$out/$name.log" | tail -n 1 | cut -c1-160) ($((SECONDS - t0)) s)"
}

# Identification against the simulated Nitinol 3 mm wire (c = 0.214, 0.278, 0.278 N·m², L = 0.82 m);
# the excitation's stability check uses nominal values 10 % / 5 % off, as `ftwire demo` does.
step identify ftw identify --excite --seed 1 --poses 10 --timeout 20 \
  --nominal-c 0.3058 0.3058 0.3058 --nominal-length 0.861
ident="$(grep '^{' "$out/identify.log" | tail -n 1)"
grep -q '"converged":true' <<<"$ident" || fail "identification did not converge: $ident"
c_got="$(grep -o '"c":\[[^]]*\]' <<<"$ident" | tr -d '"c:[]' | tr ',' ' ')"
l_got="$(grep -o '"L":[-0-9.e+]*' <<<"$ident" | cut -d: -f2)"
off="$(awk -v c="$c_got" -v l="$l_got" 'BEGIN {
    split(c, g, " "); split("0.214 0.278 0.278", t, " "); g[4] = l; t[4] = 0.82
    split("c1 c2 c3 L", n, " ")
    for (i = 1; i <= 4; i++) {
      r = (g[i] == "" ? 1e9 : g[i] / t[i] - 1); if (r < 0) r = -r
      if (r > 0.10) printf "%s %s (truth %s) ", n[i], g[i], t[i]
    } }')"
[[ -z "$off" ]] || fail "identified parameters more than 10 % off the simulated wire's: $off"
compose exec -T identify test -s /var/lib/ftwire/identify-state.json ||
  fail "identify's state file /var/lib/ftwire/identify-state.json (named volume) is missing or empty"
say "identify state persisted in the ftwire-state volume"

# Goal wrenches (N·m, N, base wire frame) near the start configuration, stable on the straight
# line from it (the two goals of `ftwire demo --quick --seed 1` on this wire).
a1=-0.017,-0.279,2.309,-15.396,-0.246,-0.112
a2=-0.077,-0.013,2.218,-13.991,0.334,-0.733
scene="$src/deploy/scenes/open.yaml"
step goto ftw goto --wrench "$a1" --timeout 120 --discover 30
grep -q '^succeeded' "$out/goto.log" || fail "goto did not report success"
plan_ok() {  # plan_ok NAME: plans a1 → a2 with ftwire-plan, checks the plan file
  local name="$1" n
  step "$name" ftw plan --scene "$scene" --start "$a1" --goal "$a2" --waypoints 8 \
    --out "$out/$name.json" --discover 30
  n=$(grep -c '"a":' "$out/$name.json" || true)
  ((n >= 2)) || fail "$name: plan file $out/$name.json has $n waypoints"
}
plan_ok plan
step track ftw track --plan "$out/plan.json" --timeout 180 --discover 30
grep -q '^succeeded' "$out/track.log" || fail "track did not report success"

# ------------------------------------------------------------------ 5. plan down, arm loop up
compose kill plan >"$out/kill-plan.log" 2>&1 || { cat "$out/kill-plan.log"; fail "docker-compose kill plan"; }
[[ "$(docker inspect -f '{{.State.Running}}' "$(compose ps -a -q plan)")" == false ]] || fail "plan still running after kill"
expect_status ftwire-sim ftwire-sensing ftwire-shape ftwire-identify ftwire-arm ||
  fail "with plan killed, ftwire status shows the five others serving and no ftwire-plan"
# (--timeout: until its lease expires the killed planner is still known to discovery, and the
# request waits for an answer that cannot come.)
if ftw plan --scene "$scene" --start "$a1" --goal "$a2" --out "$out/plan-down.json" --discover 3 \
  --timeout 5 >"$out/plan-down.log" 2>&1; then
  fail "ftwire plan succeeded with the plan container killed"
fi
say "plan container killed: five services serving, ftwire plan: $(tail -n 1 "$out/plan-down.log")"
step goto-plan-down ftw goto --wrench "$a1" --timeout 120 --discover 30
grep -q '^succeeded' "$out/goto-plan-down.log" || fail "goto with plan down did not report success"

t=$SECONDS
compose start plan >"$out/start-plan.log" 2>&1 || { cat "$out/start-plan.log"; fail "docker-compose start plan"; }
wait_healthy 7 120 || fail "plan healthy again within 120 s after start"
say "plan started again, healthy in $((SECONDS - t)) s"
plan_ok plan-restarted
step track-restarted ftw track --plan "$out/plan-restarted.json" --timeout 180 --discover 30

# ------------------------------------------------------------------ 6. crash → restart policy
plan_id="$(compose ps -a -q plan)"
restarts0="$(docker inspect -f '{{.RestartCount}}' "$plan_id")"
kill -KILL "$(docker inspect -f '{{.State.Pid}}' "$plan_id")"
t=$SECONDS
while [[ "$(docker inspect -f '{{.RestartCount}}' "$plan_id")" == "$restarts0" ]]; do
  ((SECONDS - t < 60)) || fail "plan's process was killed and the restart policy did not restart it"
  sleep 1
done
wait_healthy 7 120 || fail "plan healthy within 120 s after a crash"
expect_status "${services[@]}" || fail "six services serving after plan's crash"
say "plan crashed (SIGKILL): restarted by the restart policy, healthy in $((SECONDS - t)) s"

# ------------------------------------------------------------------ 7. SIGTERM shutdown, down -v
[[ "$keep" == 1 ]] && exit 0
t=$SECONDS
compose stop --timeout 15 >"$out/compose-stop.log" 2>&1 || { cat "$out/compose-stop.log"; fail "docker-compose stop"; }
bad=""
for id in $(compose ps -a -q); do
  code="$(docker inspect -f '{{.State.ExitCode}}' "$id")"
  [[ "$code" == 0 ]] || bad+=" $(docker inspect -f '{{.Name}}' "$id")=$code"
done
[[ -z "$bad" ]] || fail "exit codes after SIGTERM (0 expected):$bad"
say "docker-compose stop: every container exited 0 on SIGTERM ($((SECONDS - t)) s)"
compose logs --no-color --timestamps >"$out/compose.log" 2>&1 || true
compose down -v --remove-orphans >"$out/compose-down.log" 2>&1 || { cat "$out/compose-down.log"; fail "docker-compose down -v"; }
compose_up=""
[[ -z "$(compose ps -a -q 2>/dev/null)" ]] || fail "containers left after down -v"
if docker volume inspect "${project}_ftwire-state" >/dev/null 2>&1; then
  fail "volume ${project}_ftwire-state left after down -v"
fi
say "docker-compose down -v: containers and the state volume removed"
