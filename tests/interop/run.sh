#!/usr/bin/env bash
# Interop checks of every spec's outputs with the real tools: OpenSCAD and admesh (Debian),
# the Khronos glTF validator (npm, in $SOFTBOT_TOOLS/node_modules), numpy + trimesh + CadQuery + manifold3d
# (a venv at $SOFTBOT_VENV). .ci/run installs them and calls this after `cargo test`.
# A missing tool is a failure, not a skip. Prints an ok/FAIL line per check and a closing
# `interop: N passed, M failed`; exits 1 if anything failed.
set -euo pipefail
cd "$(dirname "$0")/../.."
VENV=${SOFTBOT_VENV:-/opt/softbot-venv}
TOOLS=${SOFTBOT_TOOLS:-/opt/softbot-tools}

missing=()
for tool in openscad admesh node; do
  command -v "$tool" >/dev/null || missing+=("$tool")
done
[ -f "$TOOLS/node_modules/gltf-validator/package.json" ] || missing+=("gltf-validator (npm, in $TOOLS)")
if [ ! -x "$VENV/bin/python" ] || ! "$VENV/bin/python" -c "import numpy, trimesh, cadquery, manifold3d" 2>/dev/null; then
  missing+=("numpy/trimesh/cadquery/manifold3d (venv $VENV)")
fi
if [ ${#missing[@]} -gt 0 ]; then
  printf 'interop: missing tool: %s\n' "${missing[@]}" >&2
  echo "interop: 0 passed, 1 failed"
  exit 1
fi

cargo build --release --locked --quiet
bin=target/release/softbot
out=$(mktemp -d /tmp/softbot-interop.XXXXXX)
trap 'rm -rf "$out"' EXIT
log="$out/checks.log"
: >"$log"
start=$SECONDS
for spec in specs/*.softbot; do
  name=$(basename "$spec" .softbot)
  echo "== $spec"
  rc=0
  "$bin" compile "$spec" -o "$out/$name" >"$out/$name.compile.log" 2>&1 || rc=$?
  # 3: targets not met; the best design is still written (and must still be a valid solid).
  if [ "$rc" != 0 ] && [ "$rc" != 3 ]; then
    cat "$out/$name.compile.log"
    echo "FAIL $spec: softbot compile exited $rc" | tee -a "$log"
    continue
  fi
  echo "ok   $spec: softbot compile exited $rc" | tee -a "$log"
  rc=0
  "$bin" compile "$spec" -o "$out/$name.voids" --format glb --debug-voids >/dev/null 2>&1 || rc=$?
  [ "$rc" = 0 ] || [ "$rc" = 3 ] || echo "FAIL $spec: softbot compile --debug-voids exited $rc" | tee -a "$log"
  "$bin" check --json "$spec" >"$out/$name.model.json"
  NODE_PATH="$TOOLS/node_modules" node tests/interop/validate_gltf.js "$out/$name"/*.glb "$out/$name.voids"/*.glb \
    | tee -a "$log" || true
  if grep -q '"smooth": {' "$out/$name/report.json"; then
    # A smooth spec (specs/caterpillar_smooth.softbot): its meshes are the smooth solids, so
    # the smooth checks (issue 12), with the OpenSCAD and CadQuery/STEP routes of every
    # segment and body against the smooth mesh (tests/interop/check_smooth.py --cad).
    "$VENV/bin/python" tests/interop/check_smooth.py --cad "$out/$name" | tee -a "$log" || true
  else
    "$VENV/bin/python" tests/interop/check.py "$out/$name" "$out/$name.model.json" | tee -a "$log" || true
  fi
  # The molds (issue 5): softbot mold, the glTF validator on every GLB, then trimesh,
  # manifold3d and OpenSCAD on the parts (tests/interop/check_mold.py).
  rc=0
  "$bin" mold "$spec" -o "$out/$name.mold" >"$out/$name.mold.log" 2>&1 || rc=$?
  if grep -q '"smooth": {' "$out/$name/report.json" && grep -Eq '"hole": ?\{' "$out/$name/report.json"; then
    # A smooth body with SMA anchor pins (specs/caterpillar_smooth.softbot): its smooth mold is
    # not built yet (docs/molds.md, "What is not done"), so `softbot mold` must refuse it with
    # the diagnostic and write no mold file.
    if [ "$rc" = 1 ] && grep -q "SMA anchor hole(s) with pins yet" "$out/$name.mold.log" &&
      ! ls "$out/$name.mold"/*.stl >/dev/null 2>&1; then
      echo "ok   $spec: softbot mold refuses the smooth body with anchor pins (exit 1, no mold file)" | tee -a "$log"
    else
      cat "$out/$name.mold.log"
      echo "FAIL $spec: softbot mold of a smooth body with anchor pins exited $rc (expected the refusal)" | tee -a "$log"
    fi
    continue
  fi
  if [ "$rc" != 0 ] && [ "$rc" != 3 ]; then
    cat "$out/$name.mold.log"
    echo "FAIL $spec: softbot mold exited $rc" | tee -a "$log"
    continue
  fi
  echo "ok   $spec: softbot mold exited $rc" | tee -a "$log"
  NODE_PATH="$TOOLS/node_modules" node tests/interop/validate_gltf.js "$out/$name.mold"/*.glb | tee -a "$log" || true
  "$VENV/bin/python" tests/interop/check_mold.py "$out/$name.mold" | tee -a "$log" || true
done
# Smooth bodies (issue 12): the smooth STL and GLB of a small spec in trimesh, admesh and the
# glTF validator, against the report's smooth mass properties (tests/interop/check_smooth.py).
rc=0
"$bin" compile tests/smooth/small.softbot -o "$out/smooth" --smooth 1mm --format stl,glb,json >"$out/smooth.log" 2>&1 || rc=$?
if [ "$rc" = 0 ]; then
  echo "ok   tests/smooth/small.softbot: softbot compile --smooth 1mm exited 0" | tee -a "$log"
  NODE_PATH="$TOOLS/node_modules" node tests/interop/validate_gltf.js "$out/smooth"/*.glb | tee -a "$log" || true
  "$VENV/bin/python" tests/interop/check_smooth.py "$out/smooth" | tee -a "$log" || true
else
  cat "$out/smooth.log"
  echo "FAIL tests/smooth/small.softbot: softbot compile --smooth 1mm exited $rc" | tee -a "$log"
fi
# The smooth solid in every CAD output (issue 12): flexible_hitch at 1.5 mm; the OpenSCAD
# polyhedron and the CadQuery B-rep (STEP) against the smooth mesh.
for spec in specs/flexible_hitch.softbot; do
  name=$(basename "$spec" .softbot)
  rc=0
  "$bin" compile "$spec" -o "$out/$name.smooth" --smooth 1.5mm --format stl,glb,scad,py,json >"$out/$name.smooth.log" 2>&1 || rc=$?
  if [ "$rc" = 0 ]; then
    echo "ok   $spec: softbot compile --smooth 1.5mm exited 0" | tee -a "$log"
    "$VENV/bin/python" tests/interop/check_smooth.py --cad "$out/$name.smooth" | tee -a "$log" || true
  else
    cat "$out/$name.smooth.log"
    echo "FAIL $spec: softbot compile --smooth 1.5mm exited $rc" | tee -a "$log"
  fi
done
passed=$(grep -c '^ok ' "$log" || true)
failed=$(grep -c '^FAIL' "$log" || true)
echo "interop checks took $((SECONDS - start)) s"
echo "interop: $passed passed, $failed failed"
[ "$failed" = 0 ] && [ "$passed" -gt 0 ]
