#!/usr/bin/env bash
# Compositing cost of sort-last rendering at 1920x1080 (docs/DISTRIBUTED.md): for 2, 4 and 8
# processes, binary swap against the gather-to-rank-0 baseline (PRISM_COMPOSITE=gather), the
# time and the bytes each process sends per frame, from `prism render --stats`; and, for the
# goal, the time one process takes to render a 1M-triangle share.
#   bench/distributed.sh [build/prism] [RUNS]
set -euo pipefail
prism=${1:-build/prism}
runs=${2:-3}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none
cat > "$dir/scene.json" <<'JSON'
{
  "camera": {"eye": [0, 1.5, 5], "target": [0, 0.3, 0]},
  "render": {"width": 1920, "height": 1080},
  "objects": [
    {"type": "plane", "size": 8, "divisions": 8},
    {"type": "torus", "major_radius": 1.2, "minor_radius": 0.4, "slices": 256, "rings": 128,
     "transform": {"translate": [0, 0.6, 0]}},
    {"type": "teapot", "subdivisions": 8, "transform": [{"translate": [-2, 0, 0.5]}, {"scale": 0.5}]},
    {"type": "cube", "size": 1, "transform": {"translate": [2, 0.5, 0]}}
  ]
}
JSON
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }'; }
printf '%-6s %-12s %14s %14s %14s %16s %16s\n' ranks method composite_ms cpu_ms gather_ms bytes_sent_max bytes_sent_rank0
for n in 2 4 8; do
  for method in binary-swap gather; do
    comp=() work=() gath=()
    for ((i = 0; i < runs; ++i)); do
      env=()
      [[ $method == gather ]] && env=(PRISM_COMPOSITE=gather)
      env "${env[@]}" mpirun --oversubscribe -np "$n" "$prism" render "$dir/scene.json" -o "$dir/out.png" -q \
        --distribute sort-last --threads 1 --stats > "$dir/stats.txt"
      # The frame's compositing time: the slowest process's.
      comp+=("$(sed -n 's/.*composite_ms=\([0-9.]*\).*/\1/p' "$dir/stats.txt" | sort -g | tail -1)")
      work+=("$(sed -n 's/.*composite_cpu_ms=\([0-9.]*\).*/\1/p' "$dir/stats.txt" | sort -g | tail -1)")
      gath+=("$(sed -n 's/.*gather_ms=\([0-9.]*\).*/\1/p' "$dir/stats.txt" | sort -g | tail -1)")
    done
    bmax=$(sed -n 's/.*bytes_sent=\([0-9]*\).*/\1/p' "$dir/stats.txt" | sort -g | tail -1)
    b0=$(sed -n 's/^rank=0 .*bytes_sent=\([0-9]*\).*/\1/p' "$dir/stats.txt")
    printf '%-6s %-12s %14s %14s %14s %16s %16s\n' "$n" "$method" "$(printf '%s\n' "${comp[@]}" | median)" \
      "$(printf '%s\n' "${work[@]}" | median)" \
      "$(printf '%s\n' "${gath[@]}" | median)" "$bmax" "$b0"
  done
done
# The goal's other side: one process rendering a 1M-triangle share at 1920x1080.
cat > "$dir/share1m.json" <<'JSON'
{
  "camera": {"eye": [0, 1.5, 5], "target": [0, 0.3, 0]},
  "render": {"width": 1920, "height": 1080},
  "objects": [{"type": "torus", "major_radius": 1.2, "minor_radius": 0.4, "slices": 1000, "rings": 500,
               "transform": {"translate": [0, 0.6, 0]}}]
}
JSON
"$prism" render "$dir/share1m.json" -o "$dir/s.png" -q --threads 1 --frames 3 --stats | sed 's/^/1M-triangle share, 1 thread: /'
