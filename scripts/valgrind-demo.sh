#!/usr/bin/env bash
# valgrind memcheck on the built-in demo, rendered small by both renderers; any error fails.
#   scripts/valgrind-demo.sh build/prism
set -euo pipefail
prism=${1:-build/prism}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for renderer in raster raycast; do
  valgrind --quiet --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite \
      "$prism" render --renderer "$renderer" --width 96 --height 72 --threads 2 --quiet -o "$out/demo-$renderer.png"
  test -s "$out/demo-$renderer.png"
done
echo "prism: valgrind memcheck clean on the demo (raster and raycast, 96 x 72)"
