#!/usr/bin/env bash
# One distributed-render test (tests/CMakeLists.txt registers them):
#   mpi_render.sh PRISM MPIRUN NP CHECK SCRATCH [prism render arguments...]
# CHECK:
#   same        render once in one process and once under `mpirun -np NP`; every output
#               file must be byte-identical
#   frames      the same for the numbered files of an --orbit or a scene's camera list
#   fail:R[:S]  process R fails on purpose (PRISM_TEST_FAIL_RANK=R:S): the job must end with
#               status != 0 within the timeout, print "rank R" once, and write no output
#   refused:T   the distributed render is refused with a message containing T, no output
#   error       bad input: the job fails with the single process's message, once, as rank 0's,
#               and writes no output
#   limit       a scene over --max-triangles for one process renders with NP processes, each
#               share under the limit, with the single-process bytes; --stats gives NP lines
# Arguments: @NAME.EXT is an output file (one per run); @demo renders the built-in demo;
# @scene:NAME uses a generated scene (default: "mix", several objects, a split mesh, ties);
# @stl:, @ply:, @stlscene, @plyscene generated mesh files (below); @plybad:index|truncated a
# PLY with a vertex index out of range in its last face, or cut inside its face section.
set -uo pipefail
prism=$1 mpirun=$2 np=$3 check=$4 dir=$5
shift 5
rm -rf "$dir" && mkdir -p "$dir"

# Open MPI as root (CI containers) and with more processes than cores.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_rmaps_base_oversubscribe=1
mpi=("$mpirun" --oversubscribe -np "$np")

cat > "$dir/mix.json" <<'JSON'
{
  "camera": {"eye": [0.5, 2.2, 6], "target": [0, 0.5, 0]},
  "render": {"width": 160, "height": 120},
  "lights": [{"type": "point", "position": [3, 5, 4]}],
  "materials": {"red": {"diffuse": [0.8, 0.2, 0.2]}, "blue": {"diffuse": [0.2, 0.3, 0.9]},
                "gold": {"diffuse": [0.9, 0.7, 0.2], "specular": [0.6, 0.6, 0.6], "shininess": 40}},
  "objects": [
    {"type": "plane", "size": 8, "divisions": 4},
    {"type": "cube", "size": 1, "material": "red", "transform": {"translate": [-1.8, 0.5, 0]}},
    {"type": "cube", "size": 1, "material": "blue", "transform": {"translate": [-1.8, 0.5, 0]}},
    {"type": "torus", "major_radius": 0.8, "minor_radius": 0.3, "slices": 96, "rings": 48, "material": "gold",
     "transform": {"translate": [0.4, 0.6, 0]}},
    {"type": "teapot", "subdivisions": 6, "material": "blue", "transform": [{"translate": [1.9, 0, 0.5]}, {"scale": 0.4}]},
    {"type": "sphere", "center": [0, 0.5, -1.5], "radius": 0.6, "material": "red"},
    {"type": "curve", "kind": "bezier", "points": [[-2, 0.1, 1], [-1, 2, 1], [1, 2, 1], [2, 0.1, 1]], "width": 2}
  ]
}
JSON
cat > "$dir/two_objects.json" <<'JSON'
{
  "camera": {"eye": [0, 1.5, 5], "target": [0, 0.3, 0]},
  "render": {"width": 96, "height": 72},
  "objects": [
    {"type": "cube", "size": 1, "transform": {"translate": [-0.8, 0.5, 0]}},
    {"type": "sphere", "center": [0.8, 0.5, 0], "radius": 0.5}
  ]
}
JSON

cat > "$dir/cameras.json" <<'JSON'
{
  "camera": {"target": [0, 0.3, 0], "near": 0.5, "far": 20},
  "cameras": [{"eye": [0, 1.5, 5]}, {"eye": [5, 1, 0], "near": 1, "far": 12}, {"eye": [-3, 3, 3], "fovy": 60},
              {"eye": [0, 6, 0.5]}, {"eye": [2, 0.5, -4], "ortho": 2}],
  "render": {"width": 96, "height": 72},
  "lights": [{"type": "point", "position": [3, 5, 4]}],
  "objects": [
    {"type": "plane", "size": 6, "divisions": 2},
    {"type": "cube", "size": 1, "transform": {"translate": [-0.8, 0.5, 0]}},
    {"type": "sphere", "center": [0.8, 0.5, 0], "radius": 0.5}
  ]
}
JSON

# stl FILE SLICESxRINGS: a binary STL torus of 2 x slices x rings triangles (shared vertices).
stl() {
  python3 - "$1" "${2%x*}" "${2#*x}" <<'PY'
import math, struct, sys
out, slices, rings = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
def p(i, j):
    u, v = 2 * math.pi * (i % slices) / slices, 2 * math.pi * (j % rings) / rings
    return ((1 + 0.4 * math.cos(v)) * math.cos(u), 0.4 * math.sin(v), (1 + 0.4 * math.cos(v)) * math.sin(u))
rec = struct.Struct('<12fH')
with open(out, 'wb') as f:
    f.write(b'prism test torus'.ljust(80, b' ') + struct.pack('<I', 2 * slices * rings))
    for i in range(slices):
        for j in range(rings):
            a, b, c, d = p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1)
            f.write(rec.pack(0, 0, 0, *a, *c, *b, 0))
            f.write(rec.pack(0, 0, 0, *a, *d, *c, 0))
PY
}

# ply FILE SLICESxRINGS KIND: a binary PLY torus of shared vertices. KIND "quads": little
# endian, quads with a pair of triangles every fifth cell, no normals (computed by the reader);
# "be": big endian, triangles, stored normals and colours.
ply() {
  python3 - "$1" "${2%x*}" "${2#*x}" "$3" <<'PY'
import math, struct, sys
out, slices, rings, kind = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
be = kind == 'be'
e = '>' if be else '<'
def p(i, j):
    u, v = 2 * math.pi * i / slices, 2 * math.pi * j / rings
    return ((1 + 0.4 * math.cos(v)) * math.cos(u), 0.4 * math.sin(v), (1 + 0.4 * math.cos(v)) * math.sin(u)), \
           (math.cos(v) * math.cos(u), math.sin(v), math.cos(v) * math.sin(u))
idx = lambda i, j: (i % slices) * rings + (j % rings)
faces = []
for i in range(slices):
    for j in range(rings):
        a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
        if be or (i + j) % 5 == 0:
            faces += [(a, c, b), (a, d, c)]
        else:
            faces.append((a, d, c, b))
with open(out, 'wb') as f:
    head = 'ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n' % (
        'binary_big_endian' if be else 'binary_little_endian', slices * rings)
    if be:
        head += 'property float nx\nproperty float ny\nproperty float nz\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n'
    head += 'element face %d\nproperty list uchar int vertex_indices\nend_header\n' % len(faces)
    f.write(head.encode())
    for i in range(slices):
        for j in range(rings):
            pos, n = p(i, j)
            f.write(struct.pack(e + '3f', *pos))
            if be:
                f.write(struct.pack(e + '3f', *n) + bytes([(7 * i) % 256, (11 * j) % 256, 128]))
    for fc in faces:
        f.write(struct.pack(e + 'B%di' % len(fc), len(fc), *fc))
PY
}

# The arguments of one run ("one" or "mpi"): outputs renamed per run, inputs resolved.
input=("$dir/mix.json")
declare -a rest=()
outputs=()
for a in "$@"; do
  case "$a" in
    @demo) input=(--width 160 --height 120) ;;
    @scene:*) input=("$dir/${a#@scene:}.json") ;;
    @stl:*) input=("$dir/torus.stl"); stl "$dir/torus.stl" "${a#@stl:}" ;;
    @ply:*) spec=${a#@ply:}; input=("$dir/torus.ply"); ply "$dir/torus.ply" "${spec%%:*}" "${spec#*:}" ;;
    @plybad:*)
      input=("$dir/bad.ply"); ply "$dir/bad.ply" 60x30 quads
      python3 - "$dir/bad.ply" "${a#@plybad:}" <<'PY'
import struct, sys
path, what = sys.argv[1], sys.argv[2]
data = bytearray(open(path, 'rb').read())
if what == 'index':
    data[-4:] = struct.pack('<i', 1000000)  # the last face's last corner
else:
    data = data[:-7]
open(path, 'wb').write(data)
PY
      ;;
    @plyscene)  # a scene file naming two binary PLY meshes (read by ranges) among other objects
      input=("$dir/plys.json"); ply "$dir/a.ply" 90x40 quads; ply "$dir/b.ply" 60x30 be
      cat > "$dir/plys.json" <<'JSON'
{
  "camera": {"eye": [0, 3, 5], "target": [0, 0, 0], "fovy": 45},
  "render": {"width": 160, "height": 120},
  "lights": [{"type": "point", "position": [3, 5, 4]}],
  "objects": [
    {"type": "cube", "size": 0.5, "transform": {"translate": [0, 1.2, 0]}},
    {"type": "mesh", "file": "a.ply", "transform": {"translate": [-1, 0, 0]}},
    {"type": "mesh", "file": "b.ply", "fit": true, "normals": "angle", "transform": {"translate": [1.2, 0, 0]}},
    {"type": "sphere", "center": [0, -0.5, 1], "radius": 0.4}
  ]
}
JSON
      ;;
    @stlscene)  # a scene file naming two binary STL meshes (read by ranges) among other objects
      input=("$dir/stls.json"); stl "$dir/a.stl" 90x40; stl "$dir/b.stl" 60x30
      cat > "$dir/stls.json" <<'JSON'
{
  "camera": {"eye": [0, 3, 5], "target": [0, 0, 0], "fovy": 45},
  "render": {"width": 160, "height": 120},
  "lights": [{"type": "point", "position": [3, 5, 4]}],
  "objects": [
    {"type": "cube", "size": 0.5, "transform": {"translate": [0, 1.2, 0]}},
    {"type": "mesh", "file": "a.stl", "transform": {"translate": [-1, 0, 0]}},
    {"type": "mesh", "file": "b.stl", "fit": true, "normals": "angle", "transform": {"translate": [1.2, 0, 0]}},
    {"type": "sphere", "center": [0, -0.5, 1], "radius": 0.4}
  ]
}
JSON
      ;;
    @*) outputs+=("${a#@}"); rest+=("$a") ;;
    *) rest+=("$a") ;;
  esac
done
argsFor() {  # argsFor RUN [--no-distribute]
  local run=$1 skip=0 out=()
  for a in "${rest[@]}"; do
    if ((skip)); then skip=0; continue; fi
    if [[ $2 == strip && $a == --distribute ]]; then skip=1; continue; fi
    if [[ $a == @* ]]; then out+=("$dir/$run-${a#@}"); else out+=("$a"); fi
  done
  printf '%s\n' "${input[@]}" -o "$dir/$run.png" "${out[@]}"
}
mapfile -t one < <(argsFor one strip)
mapfile -t dist < <(argsFor mpi keep)

fail() { echo "FAIL: $*" >&2; exit 1; }
compare() {  # compare A B
  cmp "$1" "$2" || fail "$2 differs from the single-process $1"
}

case "$check" in
  same)
    "$prism" render "${one[@]}" -q || fail "the single-process render failed"
    timeout 100 "${mpi[@]}" "$prism" render "${dist[@]}" -q || fail "the distributed render failed"
    compare "$dir/one.png" "$dir/mpi.png"
    for o in "${outputs[@]}"; do compare "$dir/one-$o" "$dir/mpi-$o"; done
    echo "same bytes: one.png and mpi.png ${outputs[*]} ($np processes)"
    ;;
  frames)
    "$prism" render "${one[@]}" -q || fail "the single-process render failed"
    timeout 100 "${mpi[@]}" "$prism" render "${dist[@]}" -q || fail "the distributed render failed"
    n=0
    for f in "$dir"/one_*.png; do
      compare "$f" "${f/one_/mpi_}"
      n=$((n + 1))
    done
    ((n > 1)) || fail "no frames"
    [[ $(ls "$dir"/mpi_*.png | wc -l) -eq $n ]] || fail "the frame counts differ"
    for o in "${outputs[@]}"; do  # the AOV files, numbered likewise
      for f in "$dir/one-${o%.*}"_*."${o##*.}"; do compare "$f" "${f/one-/mpi-}"; done
      [[ $(ls "$dir/mpi-${o%.*}"_* | wc -l) -eq $n ]] || fail "the $o frame counts differ"
    done
    echo "same bytes: $n frames ($np processes)"
    ;;
  fail:*)
    spec=${check#fail:}
    rank=${spec%%:*}
    start=$(date +%s)
    PRISM_TEST_FAIL_RANK=$spec timeout 60 "${mpi[@]}" "$prism" render "${dist[@]}" > "$dir/out.txt" 2> "$dir/err.txt"
    status=$?
    cat "$dir/err.txt"
    ((status != 0)) || fail "the job exited 0"
    ((status != 124)) || fail "the job hung (timeout)"
    ls "$dir"/mpi* 2>/dev/null && fail "an output file was written"
    if [[ $spec != *:exit ]]; then
      [[ $(grep -c "prism render: error: rank $rank: failing on purpose" "$dir/err.txt") -eq 1 ]] ||
        fail "expected one message naming rank $rank"
      [[ $(grep -c "prism render: error" "$dir/err.txt") -eq 1 ]] || fail "expected one message in all"
    fi
    echo "rank $rank failed: status $status after $(( $(date +%s) - start )) s, no output"
    ;;
  refused:*)
    timeout 60 "${mpi[@]}" "$prism" render "${dist[@]}" -q > "$dir/out.txt" 2> "$dir/err.txt" && fail "the job exited 0"
    cat "$dir/err.txt"
    grep -q "prism render: error: rank 0: .*${check#refused:}" "$dir/err.txt" || fail "expected: ${check#refused:}"
    ls "$dir"/mpi* 2>/dev/null && fail "an output file was written"
    echo "refused: ${check#refused:}"
    ;;
  error)
    "$prism" render "${one[@]}" -q 2> "$dir/err1.txt" && fail "the single process accepted the input"
    msg=$(sed -n 's/^prism render: error: //p' "$dir/err1.txt" | head -n 1)
    [[ -n $msg ]] || fail "no message from the single process: $(cat "$dir/err1.txt")"
    timeout 60 "${mpi[@]}" "$prism" render "${dist[@]}" -q > "$dir/out.txt" 2> "$dir/err.txt" && fail "the job exited 0"
    cat "$dir/err.txt"
    grep -qxF "prism render: error: rank 0: $msg" "$dir/err.txt" || fail "expected: rank 0: $msg"
    [[ $(grep -c "prism render: error" "$dir/err.txt") -eq 1 ]] || fail "expected one message in all"
    ls "$dir"/mpi* 2>/dev/null && fail "an output file was written"
    echo "the single process's error: $msg"
    ;;
  limit)
    total=$("$prism" render "${one[@]}" -q --stats | sed -n 's/^triangles=\([0-9]*\).*/\1/p')
    # The meshes' triangles (the analytic sphere and plane come tessellated in the total).
    limit=$((total * 45 / 100))
    "$prism" render "${one[@]}" -q --max-triangles "$limit" -o "$dir/over.png" 2> "$dir/err1.txt" &&
      fail "one process rendered a scene over --max-triangles $limit"
    grep -q "max-triangles\|limit\|maxTriangles" "$dir/err1.txt" || fail "no limit message: $(cat "$dir/err1.txt")"
    [[ -e $dir/over.png ]] && fail "an output was written over the limit"
    "$prism" render "${one[@]}" -q || fail "the single-process render failed"
    timeout 100 "${mpi[@]}" "$prism" render "${dist[@]}" -q --max-triangles "$limit" --stats > "$dir/stats.txt" ||
      fail "the distributed render under --max-triangles $limit failed"
    cat "$dir/stats.txt"
    compare "$dir/one.png" "$dir/mpi.png"
    [[ $(grep -c '^rank=.*peak_rss_mib=' "$dir/stats.txt") -eq $np ]] || fail "expected $np rank lines"
    awk -v l="$limit" '/^rank=/ { for (i = 1; i <= NF; ++i) if ($i ~ /^triangles=/) { split($i, t, "="); if (t[2] + 0 > l) bad = 1 } }
                       END { exit bad }' "$dir/stats.txt" || fail "a share is over the limit"
    if [[ ${input[0]} == *.stl || ${input[0]} == */stls.json || ${input[0]} == *.ply || ${input[0]} == */plys.json ]]; then  # each process read only its share of the files
      [[ $(grep -c '^rank=.* read=ranges ' "$dir/stats.txt") -eq $np ]] || fail "expected every process to read by ranges"
    fi
    echo "$total triangles over --max-triangles $limit: rendered by $np processes, same bytes"
    ;;
  *) fail "unknown check $check" ;;
esac
