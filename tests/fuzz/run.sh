#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz (clang++, ASan + UBSan, FTWIRE_FUZZ=ON) in their
# own build folder and runs each for a fixed time; prints executions, exec/s, coverage and the
# crashes found. Needs the Debian packages clang and libclang-rt-14-dev.
#
#   tests/fuzz/run.sh [-t SECONDS] [-s SEED] [-j JOBS] [-b BUILD_DIR] [HARNESS...]
#
# HARNESS: json_lines, config, rdt, samples_csv, recording_csv, calibration, scene (default:
# all). SECONDS per harness (default 60). SEED: libFuzzer's -seed (default: a random one; ctest
# fuzz_smoke uses 1). BUILD_DIR default build/fuzz. New inputs go to
# BUILD_DIR/fuzz-work/<harness>/ (the checked-in seeds in tests/fuzz/corpus/<harness>/ are read,
# never written); a crash, timeout (> 10 s) or OOM leaves
# its input in BUILD_DIR/fuzz-artifacts/<harness>/ — minimise it (fuzz_<harness>
# -minimize_crash=1 FILE), fix the bug and add the input as tests/fuzz/corpus/<harness>/regress-<what>.
# Exit 1 on a crash; timeouts and OOMs are counted and kept but do not fail the run; exit 77
# (skipped) without clang++.
set -euo pipefail

src=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
secs=60
seed=()
jobs=2
build="$src/build/fuzz"
while getopts "t:s:j:b:h" o; do
  case $o in
    t) secs=$OPTARG ;;
    s) seed=(-seed="$OPTARG") ;;
    j) jobs=$OPTARG ;;
    b) build=$OPTARG ;;
    *) sed -n '2,16p' "$0"; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(json_lines config rdt samples_csv recording_csv calibration scene)

command -v clang++ >/dev/null || { echo "run.sh: skipped: clang++ not found (apt-get install clang libclang-rt-14-dev)"; exit 77; }
cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ \
  -DFTWIRE_FUZZ=ON -DFTWIRE_WERROR=OFF -DFTWIRE_WITH_TORCH=OFF -DFTWIRE_BUILD_BENCH=OFF \
  -DFTWIRE_LINT_TIDY=OFF >/dev/null
targets=()
for h in "${harnesses[@]}"; do targets+=("fuzz_$h"); done
cmake --build "$build" -j "$jobs" --target "${targets[@]}"

failed=0
summary=()
# Findings of this run only (artifacts of earlier runs stay where they are, not counted again).
since=$(mktemp)
trap 'rm -f "$since"' EXIT
for h in "${harnesses[@]}"; do
  work="$build/fuzz-work/$h"
  art="$build/fuzz-artifacts/$h"
  log="$build/fuzz-$h.log"
  mkdir -p "$work" "$art"
  dict=()
  [ -f "$src/tests/fuzz/$h.dict" ] && dict=(-dict="$src/tests/fuzz/$h.dict")
  echo "== fuzz_$h: ${secs} s (log $log)"
  set +e
  # Fork mode: an input running > 10 s (-timeout) or above 2 GB is saved as timeout-*/oom-* and
  # the run goes on (known slow model inputs must not end the campaign); a crash (sanitizer
  # report, violated invariant, uncaught exception) ends it.
  "$build/bin/fuzz_$h" "$work" "$src/tests/fuzz/corpus/$h" "${dict[@]}" -fork=1 -ignore_timeouts=1 \
    -ignore_ooms=1 -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=4096 \
    -artifact_prefix="$art/" "${seed[@]}" >"$log" 2>&1
  rc=$?
  set -e
  last=$(grep -E '^#[0-9]+: cov:' "$log" | tail -1)
  execs=$(sed -E 's/^#([0-9]+):.*/\1/' <<<"$last")
  rate=$(grep -Eo 'exec/s [0-9]+' <<<"$last" | grep -Eo '[0-9]+')
  cov=$(grep -Eo 'cov: [0-9]+ ft: [0-9]+' <<<"$last")
  ott=$(grep -Eo 'oom/timeout/crash: [0-9/]+' <<<"$last")
  took=$(sed -n 's/^INFO: exiting: .* time: //p' "$log" | tail -1)
  crashes=$(find "$art" -type f -name 'crash-*' -newer "$since" | wc -l)
  slow=$(find "$art" -type f \( -name 'timeout-*' -o -name 'oom-*' -o -name 'slow-unit-*' \) -newer "$since" | wc -l)
  line="fuzz_$h: rc $rc, ${took:-?} wall, ${execs:-?} execs, last ${rate:-?} exec/s, ${cov:-cov ?} (fork-mode counts), ${ott:-}, corpus $(find "$work" -type f | wc -l) files, crashes $crashes, timeouts/ooms $slow"
  summary+=("$line")
  if [ "$rc" -ne 0 ] || [ "$crashes" -gt 0 ]; then
    failed=1
    grep -E 'ERROR|fuzz check failed|SUMMARY|Test unit written' "$log" | head -5 || true
  fi
done
printf '%s\n' "${summary[@]}"
exit $failed
