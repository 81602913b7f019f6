#!/usr/bin/env bash
# A long libFuzzer run of every parser, one after the other at nice 19, with persistent corpora.
#   scripts/fuzz.sh BUILD_DIR SECONDS_PER_TARGET [TARGET...]
# Prints one line per target (executions, corpus size, findings) and exits 1 if any target found
# something; findings are in BUILD_DIR/fuzz/findings/<target>-crash-*.
set -uo pipefail
build=${1:-build-sanitize}
seconds=${2:-600}
shift 2 || true
targets=("$@")
((${#targets[@]})) || targets=(obj mtl ply stl gltf scene image transform)
status=0
for t in "${targets[@]}"; do
  corpus=$build/fuzz/corpus/$t
  mkdir -p "$corpus" "$build/fuzz/findings" "$build/fuzz/logs"
  log=$build/fuzz/logs/$t.log
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 nice -n 19 "$build/tests/fuzz/fuzz_$t" \
      -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 -max_len=262144 -print_final_stats=1 \
      -artifact_prefix="$build/fuzz/findings/$t-" "$corpus" "$build/fuzz/seeds/$t" >"$log" 2>&1
  rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
  echo "fuzz_$t: exit $rc, $execs executions in ${seconds}s, corpus $(ls "$corpus" | wc -l) files"
  ((rc == 0)) || { status=1; grep -m3 -E 'ERROR|SUMMARY|==[0-9]+==' "$log" || true; }
done
exit $status
