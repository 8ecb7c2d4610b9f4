#!/usr/bin/env bash
# Smooth compile against rough compile (issue 12, docs/performance.md#smooth-bodies), side by
# side in one run: per spec the exit code, wall and CPU time and peak memory of `compile` with
# all default outputs, rough and `--smooth R`, the smooth solve's re-solves (on the coarse grid
# and meshes on the mesh's grid), and the triangles and bytes of every STL; then the load.
#   bench/smooth.sh [SOFTBOT] [RADIUS] [SPEC...]   (defaults: target/release/softbot, 1.5mm,
#       specs/flexible_hitch.softbot, specs/caterpillar.softbot and every bundled spec with a
#       `smooth { }` block)
set -u
bin=${1:-target/release/softbot}
radius=${2:-1.5mm}
shift $(( $# > 2 ? 2 : $# ))
specs=("$@")
if [ ${#specs[@]} -eq 0 ]; then
  specs=(specs/flexible_hitch.softbot specs/caterpillar.softbot)
  for s in specs/*.softbot; do
    grep -q '^\s*smooth\s*{' "$s" && [[ ! " ${specs[*]} " =~ " $s " ]] && specs+=("$s")
  done
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-18s %-7s %4s %8s %8s %7s %8s %11s  %s\n' spec mode exit wall_s cpu_s rss_MB cpu_x re-solves 'files (triangles, bytes)'
for spec in "${specs[@]}"; do
  name=$(basename "$spec" .softbot)
  rough_cpu=
  for mode in rough smooth; do
    d="$out/$name-$mode"
    extra=(); [ "$mode" = smooth ] && extra=(--smooth "$radius")
    /usr/bin/time -f '%e %U %S %M' -o "$d.time" "$bin" compile "$spec" -o "$d" "${extra[@]}" >"$d.stdout" 2>"$d.stderr"
    rc=$?
    # (a failing command's first line is "Command exited with non-zero status N")
    read -r wall user sys rss < <(tail -1 "$d.time")
    cpu=$(echo "$user + $sys" | bc)
    [ "$mode" = rough ] && rough_cpu=$cpu
    ratio=$(echo "scale=0; $cpu / ($rough_cpu + 0.005)" | bc)
    resolves=-
    if [ "$mode" = smooth ] && [ -f "$d/report.json" ]; then
      resolves=$(python3 -c 'import json,sys; r=json.load(open(sys.argv[1]))
print(",".join("%d/%d" % (s["smooth"]["resolves"], len(s["smooth"]["iterations"])) for s in r["segments"] if s.get("smooth")))' "$d/report.json")
    fi
    files=""
    for stl in "$d"/*.stl; do
      [ -f "$stl" ] || continue
      bytes=$(stat -c %s "$stl")
      # binary STL: 84-byte header + 50 bytes per triangle
      files="$files $(basename "$stl" .stl) ($(( (bytes - 84) / 50 )), $bytes)"
    done
    printf '%-18s %-7s %4s %8.2f %8.2f %7.0f %8s %11s %s\n' "$name" "$mode" "$rc" "$wall" "$cpu" "$(echo "$rss / 1024" | bc)" \
      "$([ "$mode" = smooth ] && echo "${ratio}x" || echo 1x)" "$resolves" "$files"
    [ "$rc" != 0 ] && grep -m1 -h "×\|error" "$d.stderr" | sed 's/^/    /'
  done
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)  (re-solves: all re-solves / meshes on the mesh's grid)"
