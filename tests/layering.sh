#!/usr/bin/env bash
# The one-way rule of analysis/ (analysis/CMakeLists.txt): cli -> report -> sweep ->
# stats, run. Every header of include/sasmc/analysis/ belongs to one room; a source file or header of a
# room may include the headers of its own room and of the rooms below it, never above. A header that
# no room owns fails too, so a new one must be placed.
set -euo pipefail
root="$1"
declare -A rank=([run]=0 [stats]=0 [sweep]=1 [report]=2 [cli]=3)
declare -A owner=(
  [reproduce]=run [claims]=run [output]=run [source_paths]=run [json_file]=run
  [stats]=stats
  [sweep]=sweep [sweep_schema]=sweep [store]=sweep [merge]=sweep [mpi_sweep]=sweep [estimate]=sweep [sample_cmd]=sweep
  [report]=report [summary]=report [sweep_table]=report [by_parameter]=report [mutation_table]=report
  [chatter]=report [metric_traits]=report
  [reproduce_cmd]=cli [check_cmd]=cli [falsify_cmd]=cli [replay_cmd]=cli [latency_cmd]=cli
)
fail=0
for h in "$root"/analysis/include/sasmc/analysis/*.hpp; do
  n="$(basename "$h" .hpp)"
  [ -n "${owner[$n]:-}" ] || { echo "layering: $h belongs to no room (tests/layering.sh)"; fail=1; }
done
check() {  # FILE ROOM
  local f="$1" room="$2"
  while read -r inc; do
    local o="${owner[$inc]:-}"
    [ -n "$o" ] || continue
    if [ "${rank[$o]}" -gt "${rank[$room]}" ] || { [ "$o" != "$room" ] && [ "${rank[$o]}" -eq "${rank[$room]}" ]; }; then
      echo "layering: $f ($room) includes $inc.hpp ($o): the rule is cli -> report -> sweep -> stats, run"
      fail=1
    fi
  done < <(grep -o '#include "sasmc/analysis/[a-z_]*\.hpp"' "$f" | sed 's/.*analysis\///; s/\.hpp"//')
}
for room in cli report sweep stats run; do
  while read -r f; do check "$f" "$room"; done < <(find "$root/analysis/src/$room" -name '*.cpp' -o -name '*.hpp')
done
for h in "$root"/analysis/include/sasmc/analysis/*.hpp; do
  n="$(basename "$h" .hpp)"
  [ -n "${owner[$n]:-}" ] && check "$h" "${owner[$n]}"
done
n_flat="$(find "$root/analysis/src" -maxdepth 1 -name '*.cpp' | wc -l)"
[ "$n_flat" -eq 0 ] || { echo "layering: $n_flat source files in analysis/src itself, outside the rooms"; fail=1; }
[ "$fail" -eq 0 ] && echo "layering: ok"
exit "$fail"
