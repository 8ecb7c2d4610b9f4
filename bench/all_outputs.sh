#!/usr/bin/env bash
# Every output of every bundled spec and regression case, into one directory, so two builds can
# be compared with `diff -r` (issue 11: a refactor must leave every output byte-identical).
#   bench/all_outputs.sh OUTDIR [SOFTBOT]      (SOFTBOT defaults to target/release/softbot)
# Per spec: compile (all default formats + mjcf, with molds), check --json, eval, fmt; stdout
# and stderr of each command are kept too (the table, warnings, diagnostics).
set -u
out=${1:?usage: bench/all_outputs.sh OUTDIR [SOFTBOT]}
bin=${2:-target/release/softbot}
mkdir -p "$out"
for spec in specs/*.softbot tests/cases/ok/*.softbot; do
  name=$(basename "$spec" .softbot)
  d="$out/$name"; mkdir -p "$d"
  "$bin" compile "$spec" -o "$d/compile" --mold --format stl,glb,scad,py,json,html,mjcf >"$d/compile.stdout" 2>"$d/compile.stderr"; echo $? >"$d/compile.rc"
  "$bin" check "$spec" >"$d/check.stdout" 2>"$d/check.stderr"; echo $? >"$d/check.rc"
  "$bin" check "$spec" --json >"$d/check.json" 2>/dev/null
  "$bin" eval "$spec" >"$d/eval.stdout" 2>"$d/eval.stderr"; echo $? >"$d/eval.rc"
  "$bin" fmt "$spec" >"$d/fmt.stdout" 2>"$d/fmt.stderr"; echo $? >"$d/fmt.rc"
done
# every rejected case of the corpus (tests/cases/, docs/testing.md): its diagnostics; the
# files keep the names of the corpora they came from (bad, bad_compile, bad_mold)
for stage in check compile mold; do
  for spec in tests/cases/$stage/*.softbot; do
    case $stage in
      check) name=bad__$(basename "$spec" .softbot); cmd=(check "$spec") ;;
      compile) name=bad_compile__$(basename "$spec" .softbot); cmd=(compile "$spec" -o "$out/.scratch/$name") ;;
      mold) name=bad_mold__$(basename "$spec" .softbot); cmd=(mold "$spec" -o "$out/.scratch/$name") ;;
    esac
    NO_COLOR=1 "$bin" "${cmd[@]}" >"$out/$name.stdout" 2>"$out/$name.stderr"; echo $? >"$out/$name.rc"
  done
done
rm -rf "$out/.scratch"
# what differs between two runs on purpose: the output directory's name and wall-clock times
find "$out" -name '*.stdout' -o -name '*.stderr' | while read -r f; do
  sed -i -e "s#$out#OUT#g" -e 's/[0-9.]\+ ms$/<t> ms/' "$f"
done
