#!/usr/bin/env bash
# A long libFuzzer run of every parser, one after the other at nice 19 (FUZZ_NICE), with persistent corpora.
#   scripts/fuzz.sh BUILD_DIR SECONDS_PER_TARGET [TARGET...]
# Prints one line per target (wall and CPU seconds, executions, corpus size, findings) and a
# total, and exits 1 if any target found something; findings are in
# BUILD_DIR/fuzz/findings/<target>-crash-* (or leak-, timeout-, oom-), logs in BUILD_DIR/fuzz/logs.
# CPU seconds are what the fuzzer process got (user + system): at nice 19 on a busy machine
# they can be far fewer than the wall seconds. libFuzzer's -timeout (FUZZ_TIMEOUT, default 30 s
# per input) counts wall seconds, so on a machine that starves the nice-19 process raise it:
# an input that needs 0.5 s of CPU was reported as a 34-second "timeout" there.
set -uo pipefail
build=${1:-build-sanitize}
seconds=${2:-600}
shift 2 || true
targets=("$@")
((${#targets[@]})) || targets=(obj mtl ply stl gltf scene image transform)
status=0
total_cpu=0
total_execs=0
for t in "${targets[@]}"; do
  corpus=$build/fuzz/corpus/$t
  mkdir -p "$corpus" "$build/fuzz/findings" "$build/fuzz/logs"
  log=$build/fuzz/logs/$t.log
  before=$(ls "$build/fuzz/findings" | grep -c "^$t-" || true)
  start=$(date +%s)
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 /usr/bin/time -f 'cpu %U %S' -o "$log.time" \
      nice -n "${FUZZ_NICE:-19}" "$build/tests/fuzz/fuzz_$t" \
      -max_total_time="$seconds" -timeout="${FUZZ_TIMEOUT:-30}" -rss_limit_mb=2048 -max_len=262144 -print_final_stats=1 \
      -artifact_prefix="$build/fuzz/findings/$t-" "$corpus" "$build/fuzz/seeds/$t" >"$log" 2>&1
  rc=$?
  wall=$(($(date +%s) - start))
  cpu=$(awk '/^cpu/ {printf "%d", $2 + $3}' "$log.time" 2>/dev/null)
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  after=$(ls "$build/fuzz/findings" | grep -c "^$t-" || true)
  echo "fuzz_$t: exit $rc, ${wall}s wall, ${cpu:-?}s CPU, $execs executions, corpus $(ls "$corpus" | wc -l) files," \
       "$((after - before)) new findings"
  total_cpu=$((total_cpu + ${cpu:-0}))
  total_execs=$((total_execs + ${execs:-0}))
  ((rc == 0)) || { status=1; grep -m3 -E 'ERROR|SUMMARY|==[0-9]+==' "$log" || true; }
done
echo "total: ${total_cpu}s CPU, $total_execs executions"
exit $status
