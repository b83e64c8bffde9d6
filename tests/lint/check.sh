#!/usr/bin/env bash
# Lint gate for project code (never generated code): clang-format, clang-tidy, or the layering rule.
# Usage: check.sh format|tidy|layering <source_dir> <build_dir>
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
  tidy)
    # Scope: the process and middleware glue (services, DDS, config, service base, process
    # supervision, bridges), where bugprone/performance findings matter most, keeps this test
    # within the CI budget on 2 cores (clang-tidy parses Eigen/OMPL-heavy numerics at ~12 s per
    # file). FTWIRE_TIDY_ALL=1 checks every project translation unit.
    scope='^(services/|common/(dds|config|service|process|bridge)/)'
    [ "${FTWIRE_TIDY_ALL:-0}" = 1 ] && scope='.'
    # Only translation units that are part of this build (compile_commands.json).
    mapfile -t tus < <(printf '%s\n' "${files[@]}" | grep -E '\.cpp$' | grep -E "$scope" | while read -r f; do
                         grep -q "\"file\": \"$src/$f\"" "$build/compile_commands.json" && echo "$f"; done)
    printf '%s\n' "${tus[@]}" | xargs -P 2 -n 4 clang-tidy -p "$build" --quiet 2> >(grep -v -E '^[0-9]+ warnings? generated|^Suppressed|^Use -header-filter' >&2)
    echo "clang-tidy: ${#tus[@]} translation units clean"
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
  *) echo "usage: check.sh format|tidy|layering <src> <build>" >&2; exit 2 ;;
esac
