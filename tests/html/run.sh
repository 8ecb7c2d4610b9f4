#!/usr/bin/env bash
# report.html in a real browser (issue 15): compile every bundled spec (with its molds), redraw
# the kept FEA report, and render each page in headless Chromium (tests/html/render.js). Fails
# on a console error, a missing figure or an element outside the page; keeps the screenshots
# (light and dark) in target/report-screenshots/. Needs Debian's chromium and puppeteer-core
# in $SOFTBOT_TOOLS/html (.ci/run installs both); fails loudly when either is missing.
set -euo pipefail
cd "$(dirname "$0")/../.."
tools="${SOFTBOT_TOOLS:-/opt/softbot-tools}/html"
export CHROMIUM="${CHROMIUM:-/usr/bin/chromium}"
[ -x "$CHROMIUM" ] || { echo "chromium is missing ($CHROMIUM): apt-get install -y chromium" >&2; exit 1; }
command -v node >/dev/null || { echo "node is missing: apt-get install -y nodejs" >&2; exit 1; }
[ -f "$tools/node_modules/puppeteer-core/package.json" ] ||
  { echo "puppeteer-core is missing in $tools: npm install --prefix $tools puppeteer-core@24.43.1" >&2; exit 1; }

out=target/report-html
shots=target/report-screenshots
rm -rf "$out" "$shots"
mkdir -p "$out"
cargo build --release --locked --quiet
for spec in specs/*.softbot; do
  name=$(basename "$spec" .softbot)
  code=0
  # A smooth spec (specs/caterpillar_smooth.softbot) has anchor pins, whose smooth mold is
  # refused (docs/molds.md, "What is not done"; tests/interop checks the refusal): drawn
  # without molds.
  mold=--mold
  grep -q "smooth {" "$spec" && mold=
  ./target/release/softbot compile "$spec" -o "$out/$name" $mold >"$out/$name.log" 2>&1 || code=$?
  # 3: a bundled layout that cannot meet every target (the pyramidal ones); still drawn.
  case $code in
    0 | 3) ;;
    *) cat "$out/$name.log" >&2; echo "softbot compile $spec exited with $code" >&2; exit 1 ;;
  esac
  [ -f "$out/$name/report.html" ] || { echo "softbot compile $spec wrote no report.html" >&2; exit 1; }
done
# The FEA sections: real `softbot verify` and `compile --fea-loop` reports kept as test input
# (tests/html/*/report.json), redrawn.
for kept in tests/html/*/report.json; do
  name=$(basename "$(dirname "$kept")")
  mkdir -p "$out/$name"
  cp "$kept" "$out/$name/report.json"
  ./target/release/softbot report "$out/$name/report.json" >/dev/null
done
NODE_PATH="$tools/node_modules" node tests/html/render.js "$shots" "$out"/*/report.html
