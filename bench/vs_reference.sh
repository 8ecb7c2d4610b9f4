#!/usr/bin/env bash
# softbot against the Python reference (numpy + scipy SLSQP, ../shared/reference) on the same
# problem, in one run: the flexible-hitch segment, rho = 1080 kg/m^3, E = 0.15 MPa (the
# reference's settings), the six Table 2 targets. Prints time per start, the accuracy each
# reached, and the ratio. Usage: bench/vs_reference.sh [STARTS]   (default 16)
set -euo pipefail
cd "$(dirname "$0")/.."
STARTS=${1:-16}
REF=../shared/reference/prism_reference.py
[ -f "$REF" ] || { echo "missing $REF" >&2; exit 1; }
PY=${PYTHON:-python3}
if ! $PY -c "import numpy, scipy" 2>/dev/null; then
  echo "installing numpy and scipy for the reference..." >&2
  $PY -m pip install --quiet numpy scipy
fi
cargo build --release --quiet
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
# The reference uses the paper's plain springs-in-series stiffness: pose softbot the same problem.
SPEC="$OUT/flexible_hitch_series.softbot"
sed 's/^\(    length = 2 \* Lga;\)$/\1\n    stiffness_model = series;/' specs/flexible_hitch.softbot > "$SPEC"
grep -q "stiffness_model = series;" "$SPEC" || { echo "could not set the series model in $SPEC" >&2; exit 1; }

# softbot: best of 3 runs of the whole solve (all starts + the polish of the winner), from
# report.json's timing, for each of its two methods.
softbot_run() {
  local best=""
  for _ in 1 2 3; do
    ./target/release/softbot compile "$SPEC" -o "$OUT" --format json --timings --starts "$STARTS" \
        --method "$1" -D rho=1080kg/m^3 -D E=0.15MPa >/dev/null
    local s
    s=$($PY -c "import json;r=json.load(open('$OUT/report.json'))['segments'][0];print(r['solver']['seconds'])")
    if [ -z "$best" ] || $PY -c "import sys; sys.exit(0 if $s < $best else 1)"; then best=$s; fi
  done
  $PY -c "
import json;r=json.load(open('$OUT/report.json'))['segments'][0]
print($best, r['mean_rel_error']*100, r['solver']['evaluations'])"
}
read -r best sb_err sb_evals < <(softbot_run gauss-newton)
read -r best_slsqp slsqp_err slsqp_evals < <(softbot_run slsqp)

# The reference: the same number of starts, cost 'sq' (the same objective) and 'abs-epi'.
REFOUT=$(OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 $PY - "$STARTS" <<PYEOF
import sys, time
sys.path.insert(0, "../shared/reference")
import numpy as np
import prism_reference as pr
starts = int(sys.argv[1])
topo = pr.make_flexible_hitch()
for cost in ("sq", "abs-epi"):
    t0 = time.perf_counter()
    best, runs = pr.multistart(topo, 0.15e6, cost=cost, starts=starts, seed=0)
    dt = time.perf_counter() - t0
    per = np.median([r["time"] for r in runs])
    print(cost, dt, per, best["mean_err"], sum(r["model_evals"] for r in runs))
PYEOF
)
echo "flexible hitch, E = 0.15 MPa, rho = 1080 kg/m^3, $STARTS starts"
printf "%-34s %12s %14s %16s %12s\n" "solver" "total ms" "ms per start" "mean error %" "evaluations"
sb_per=$($PY -c "print($best*1000/($STARTS+1))")
printf "%-34s %12.2f %14.3f %16.2e %12s\n" "softbot (Gauss-Newton SQP)" "$($PY -c "print($best*1000)")" "$sb_per" "$sb_err" "$sb_evals"
printf "%-34s %12.2f %14.3f %16.2e %12s\n" "softbot --method slsqp" "$($PY -c "print($best_slsqp*1000)")" "$($PY -c "print($best_slsqp*1000/($STARTS+1))")" "$slsqp_err" "$slsqp_evals"
while read -r cost total per err evals; do
  printf "%-34s %12.2f %14.3f %16.2e %12s\n" "reference scipy SLSQP ($cost)" "$($PY -c "print($total*1000)")" "$($PY -c "print($per*1000)")" "$err" "$evals"
  ratio=$($PY -c "print(f'{($per*1000)/$sb_per:.0f}')")
  echo "  -> softbot is ${ratio}x faster per start than the reference's $cost (median start vs softbot's mean)"
done <<< "$REFOUT"
