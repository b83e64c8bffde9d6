#!/usr/bin/env bash
# Lint gate for project code (never generated code): clang-format, clang-tidy, or the layering rule.
# Usage: check.sh format|tidy|tidy-update|layering <source_dir> <build_dir>
set -euo pipefail
mode=$1; src=$2; build=$3
cd "$src"
mapfile -t files < <(git ls-files --cached --others --exclude-standard -- 'common/*' 'services/*' 'tests/*' \
                     | grep -E '\.(cpp|hpp)$' | while read -r f; do [ -f "$f" ] && echo "$f"; done)
case "$mode" in
  format)
    clang-format --dry-run -Werror "${files[@]}"
    echo "clang-format: ${#files[@]} files clean"
    ;;
  tidy | tidy-update)
    # Scope: the process and middleware glue (services, DDS, config, service base, process
    # supervision, bridges), where bugprone/performance findings matter most. FTWIRE_TIDY_ALL=1
    # checks every project translation unit. clang-tidy takes 10-170 s per unit here, so a unit
    # whose preprocessed input is unchanged since a clean run (tests/lint/tidy-clean.txt) is not
    # checked again; FTWIRE_TIDY_FULL=1 checks all. tidy-update records the clean ones (tidy.py).
    scope='^(services/|common/(dds|config|service|process|bridge)/)'
    [ "${FTWIRE_TIDY_ALL:-0}" = 1 ] && scope='.'
    args=(--scope "$scope")
    [ "${FTWIRE_TIDY_FULL:-0}" = 1 ] && args+=(--full)
    [ "$mode" = tidy-update ] && args+=(--update)
    exec python3 "$src/tests/lint/tidy.py" "$src" "$build" "${args[@]}"
    ;;
  layering)
    # Code that runs on the robot never depends on the simulator (DESIGN.md §2): no library in
    # common/ other than common/sim, and no service other than ftwire-sim and the operator CLI,
    # may include a ftwire/sim/ header or link ftwire::sim.
    bad=$( (git ls-files --cached --others --exclude-standard -- 'common/*' 'services/*' \
              | grep -v -E '^(common/sim/|services/sim/|services/cli/)' \
              | grep -E '(\.(cpp|hpp)|CMakeLists\.txt)$' \
              | while read -r f; do [ -f "$f" ] && grep -l -E '#include "ftwire/sim/|ftwire::sim\b|ftwire_sim\b' "$f"; done) || true)
    if [ -n "$bad" ]; then
      echo "layering: robot-side code depends on common/sim:" >&2
      printf '  %s\n' $bad >&2
      exit 1
    fi
    echo "layering: no robot-side library or service depends on common/sim"
    ;;
  *) echo "usage: check.sh format|tidy|tidy-update|layering <src> <build>" >&2; exit 2 ;;
esac
