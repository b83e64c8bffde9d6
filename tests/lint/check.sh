#!/usr/bin/env bash
# Lint gate for project code (never generated code): clang-format or clang-tidy.
# Usage: check.sh format|tidy <source_dir> <build_dir>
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
  *) echo "usage: check.sh format|tidy <src> <build>" >&2; exit 2 ;;
esac
