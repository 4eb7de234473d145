#!/usr/bin/env bash
# clang-tidy (.clang-tidy) on the library's and the command line's sources, with the compile
# commands of the build folder $1 (default build), $2 translation units at a time (default 2).
# Exit 1 on any finding in the repository's own files, 2 when there is nothing to check with.
#
# In a unity build (the default) the sources are compiled in batches: tidy runs on the batches
# (build/CMakeFiles/cdcr_*.dir/Unity/unity_N_cxx.cxx), so the heavy headers (Eigen, Boost,
# fmt, yaml-cpp) are parsed once per batch instead of once per source file, about four times
# faster; the sources compiled on their own are checked on their own. Every source file of
# src/ and apps/ is checked exactly once either way. A batch #includes its .cpp files, which
# bugprone-suspicious-include reports at the batch's own lines: those findings are of the
# build's generated files, not ours, and are not counted.
set -euo pipefail
BUILD=${1:-build}
JOBS=${2:-2}
DB="$BUILD/compile_commands.json"
[ -f "$DB" ] || { echo "tidy: no $DB (run make build)" >&2; exit 2; }
ROOT=$PWD
start=$(date +%s)

mapfile -t sources < <(git ls-files 'src/*.cpp' 'apps/*.cpp')
# The translation units of the compile database, and what each unity batch includes.
mapfile -t units < <(/usr/bin/python3 - "$DB" "$ROOT" "${sources[@]}" <<'EOF'
import json, os, re, sys
db, root, sources = sys.argv[1], sys.argv[2], sys.argv[3:]
wanted = {os.path.join(root, s) for s in sources}
covered, units = set(), []
entries = json.load(open(db))
files = []
for e in entries:
    f = e["file"] if os.path.isabs(e["file"]) else os.path.join(e["directory"], e["file"])
    files.append(os.path.normpath(f))
# Batches first: a source in a batch is checked there.
for f in files:
    if "/Unity/unity_" in f and re.search(r"/cdcr_(core|io|tuning|cli)\.dir/", f) and f not in units:
        inc = set(re.findall(r'#include "([^"]+)"', open(f).read()))
        if inc & wanted:
            units.append(f)
            covered |= inc
for f in files:
    if f in wanted and f not in covered and f not in units:
        units.append(f)
        covered.add(f)
missing = sorted(wanted - covered)
for m in missing:  # a source the build does not compile (e.g. an option turned off): checked alone
    units.append(m)
print("\n".join(units))
EOF
)
[ "${#units[@]}" -gt 0 ] || { echo "tidy: no translation units found in $DB" >&2; exit 2; }

log="$BUILD/tidy.log"
: > "$log"
printf '%s\n' "${units[@]}" | xargs -P "$JOBS" -I{} sh -c 'clang-tidy -p "$1" --quiet "$2" > "$1/tidy.$(basename "$2").$$.log" 2>&1; exit 0' _ "$BUILD" {}
cat "$BUILD"/tidy.*.log >> "$log" 2>/dev/null || true
rm -f "$BUILD"/tidy.*.*.log
# Our findings: those located in the repository's sources and headers (not in the build
# folder's generated batches, not in system headers), each reported once.
build_abs=$(cd "$BUILD" && pwd)
findings=$(grep -E "^/[^ ]+:[0-9]+:[0-9]+: (warning|error):" "$log" | grep -v "^$build_abs/" | grep "^$ROOT/" | sort -u || true)
count=$(printf '%s' "$findings" | grep -c . || true)
[ -n "$findings" ] && printf '%s\n' "$findings"
echo "tidy: ${#sources[@]} source files in ${#units[@]} translation units, $(($(date +%s) - start)) s: $([ "$count" -eq 0 ] && echo clean || echo "$count findings (full log: $log)")"
[ "$count" -eq 0 ]
