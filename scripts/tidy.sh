#!/usr/bin/env bash
# clang-tidy (.clang-tidy) on the library's and the command line's sources, two at a time,
# with the compile commands of the build folder $1 (default build). Exit 1 on any finding.
set -euo pipefail
BUILD=${1:-build}
JOBS=${2:-2}
[ -f "$BUILD/compile_commands.json" ] || { echo "tidy: no $BUILD/compile_commands.json (run make build)" >&2; exit 2; }
mapfile -t files < <(git ls-files 'src/*.cpp' 'apps/*.cpp')
start=$(date +%s)
run-clang-tidy -p "$BUILD" -j "$JOBS" -quiet "${files[@]/#/$PWD/}" > "$BUILD/tidy.log" 2>&1 || status=$?
status=${status:-0}
# run-clang-tidy prints every command and clang's "N warnings generated" (from system
# headers, filtered out by HeaderFilterRegex): show only our findings.
grep -E "^/.*(warning|error):|^ +\^|NOLINT" "$BUILD/tidy.log" | grep -v "warnings generated" || true
echo "tidy: ${#files[@]} files in $(( $(date +%s) - start )) s, $([ "$status" -eq 0 ] && echo clean || echo "findings (full log: $BUILD/tidy.log)")"
exit "$status"
