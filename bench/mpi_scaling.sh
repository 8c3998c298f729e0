#!/usr/bin/env bash
# MPI scaling: wall time of one sweep run as 1 rank x 1 thread, 2 MPI ranks x 1 thread and
# 1 rank x 2 threads (threads alone), each REPS times, medians printed as a Markdown table with
# the two ratios and their targets (2 ranks >= 1.8x one rank; MPI overhead <= 5% against
# threads alone). Also checks that every run's exported rows are the single-process rows.
#
# Usage: bench/mpi_scaling.sh BUILD_DIR [SAMPLES=200] [REPS=3]
# The sweep: scenarios/nightly.toml (experiment plant, 6 parameters, 6 controllers, LHS) with
# SAMPLES samples (an LHS of another size: not a prefix of the nightly sweep).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "$1" && pwd)"; samples="${2:-200}"; reps="${3:-3}"
sasmc="$build/analysis/sasmc"; sasmc_mpi="$build/analysis/sasmc-mpi"
mpirun="$(command -v mpirun)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
sed -e "s|^samples = .*|samples = $samples|" -e "s|^base = \"paper-experiment.toml\"|base = \"$root/scenarios/paper-experiment.toml\"|" \
  "$root/scenarios/nightly.toml" > "$work/sweep.toml"
grep -q "^samples = $samples" "$work/sweep.toml" && grep -q "^base = \"$root/" "$work/sweep.toml" \
  || { echo "could not derive the bench sweep from scenarios/nightly.toml"; exit 1; }

run() {  # run NAME CMD...: "wall cpu" seconds (cpu: user + system of the command and its children)
  local name="$1"; shift
  rm -f "$work/$name.db"*
  /usr/bin/time -f "%e %U %S" -o "$work/time.txt" "$@" >/dev/null
  "$sasmc" export "$work/$name.db" --csv "$work/$name.csv"
  if [ -f "$work/ref.csv" ]; then cmp -s "$work/ref.csv" "$work/$name.csv" || { echo "$name: rows differ" >&2; exit 1; }
  else cp "$work/$name.csv" "$work/ref.csv"; fi
  awk '{print $1, $2 + $3}' "$work/time.txt"
}
median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }

declare -A t med lo label
declare -A cpu
add() {  # add KEY "wall cpu"
  t[$1]+="${2% *} "
  cpu[$1]+="${2#* } "
}
for ((r = 1; r <= reps; r++)); do
  add r1t1 "$(run r1t1 "$sasmc" sweep "$work/sweep.toml" --db "$work/r1t1.db" --threads 1 --quiet)"
  add r2t1 "$(run r2t1 "$mpirun" --allow-run-as-root -np 2 "$sasmc_mpi" sweep "$work/sweep.toml" --db "$work/r2t1.db" --threads 1 --quiet)"
  add r1t2 "$(run r1t2 "$sasmc" sweep "$work/sweep.toml" --db "$work/r1t2.db" --threads 2 --quiet)"
  echo "rep $r: ${t[r1t1]} / ${t[r2t1]} / ${t[r1t2]}" >&2
done
stat() { tr ' ' '\n' <<<"${t[$1]}" | grep . | $2; }
minimum() { sort -g | head -1; }
for k in r1t1 r2t1 r1t2; do med[$k]=$(stat $k median); lo[$k]=$(stat $k minimum); done
ratio() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.3f", a / b}'; }
echo "| run | wall: min of $reps | median | samples/s (min) | all walls [s] | CPU (user + sys) [s] |"
echo "|---|---:|---:|---:|---|---|"
label=([r1t1]='1 rank x 1 thread (`sasmc sweep --threads 1`)' [r2t1]='2 ranks x 1 thread (`mpirun -np 2 sasmc sweep --threads 1`)'
       [r1t2]='1 rank x 2 threads (`sasmc sweep --threads 2`)')
for k in r1t1 r2t1 r1t2; do
  printf '| %s | %.2f s | %.2f s | %.2f | %s| %s|\n' "${label[$k]}" "${lo[$k]}" "${med[$k]}" \
    "$(awk -v n="$samples" -v x="${lo[$k]}" 'BEGIN {print n / x}')" "${t[$k]}" "${cpu[$k]}"
done
for s in lo med; do
  declare -n v=$s
  printf '\n%s: speed-up of 2 ranks over 1 rank %sx (target >= 1.8x); MPI overhead against threads alone %+.1f %% (target <= 5 %%).' \
    "$([ $s = lo ] && echo "From the minima" || echo "From the medians")" "$(ratio "${v[r1t1]}" "${v[r2t1]}")" \
    "$(awk -v a="${v[r2t1]}" -v b="${v[r1t2]}" 'BEGIN {print 100 * (a / b - 1)}')"
done
echo
echo "Rows of every run identical to the first (exported CSV compared byte for byte). Load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)."
