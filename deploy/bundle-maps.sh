#!/usr/bin/env bash
# Bundles every shipped map: data/maps/NAME.map -> BUILD_DIR/maps/NAME.lcmap (the server's
# default --maps), with `lcplan-prep bundle`. A bundle newer than both its .map and the
# lcplan-prep binary is kept as it is. Usage: deploy/bundle-maps.sh BUILD_DIR
set -euo pipefail

if [[ $# -ne 1 ]]; then
  echo "usage: $0 BUILD_DIR" >&2
  exit 2
fi
build_dir=$1
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
prep="$build_dir/bin/lcplan-prep"
if [[ ! -x $prep ]]; then
  echo "$0: $prep not found; build it first (make build)" >&2
  exit 1
fi
out_dir="$build_dir/maps"
mkdir -p "$out_dir"

built=0
kept=0
shopt -s nullglob
for map in "$root"/data/maps/*.map; do
  name=$(basename "$map" .map)
  bundle="$out_dir/$name.lcmap"
  if [[ -f $bundle && $bundle -nt $map && $bundle -nt $prep ]]; then
    kept=$((kept + 1))
    continue
  fi
  if ! "$prep" bundle "$map" -o "$bundle" >/dev/null; then
    echo "$0: bundling $map failed" >&2
    exit 1
  fi
  built=$((built + 1))
done
echo "maps: $built bundled, $kept up to date in $out_dir"
