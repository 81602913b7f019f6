#!/bin/sh
# The portable build: with -DPRISM_SIMD=OFF (PRISM_NO_SIMD) no translation unit of the library
# includes an intrinsics header, so the build works on any architecture (ARM, RISC-V...). Every
# library source such a build compiles is run through the preprocessor (-M: the headers it
# includes) with the build's definition; any *intrin.h, arm_neon.h or altivec.h fails the test.
#
#   no_intrinsics.sh CXX SOURCE_DIR [SOURCE...]   (the SOURCEs: what a PRISM_SIMD=OFF build leaves out)
set -eu
cxx=$1
root=$2
shift 2
list=$(mktemp)
trap 'rm -f "$list" "$list.found"' EXIT
find "$root/src" -name '*.cpp' | sort >"$list"
for skip in "$@"; do
    grep -vxF "$skip" "$list" >"$list.found" || true
    mv "$list.found" "$list"
done
count=$(wc -l <"$list")
if [ "$count" -lt 50 ]; then
    echo "no_intrinsics: only $count sources under $root/src" >&2
    exit 1
fi
# Two at a time; a file that does not preprocess is reported as such.
xargs -P 2 -n 1 sh -c '
    deps=$("$0" -std=c++20 -DPRISM_NO_SIMD=1 -I"$1/include" -I"$1/src" -M -MG "$2") || { echo "$2: does not preprocess"; exit 0; }
    printf "%s\n" "$deps" | tr " \\\\" "\n\n" | grep -E "(intrin|arm_neon|arm_sve|altivec)\.h$" | sed "s|^|$2 includes |" || true
' "$cxx" "$root" <"$list" >"$list.found"
if [ -s "$list.found" ]; then
    echo "no_intrinsics: with PRISM_NO_SIMD these translation units include intrinsics headers:" >&2
    sort -u "$list.found" | head -50 >&2
    exit 1
fi
echo "no_intrinsics: $count translation units, none includes an intrinsics header with PRISM_NO_SIMD"
