#!/usr/bin/env bash
# The one-way rule of analysis/ (analysis/CMakeLists.txt): cli -> report -> sweep -> stats, run.
# A header's room is its folder (include/sasmc/analysis/ROOM/NAME.hpp), the same rooms as src/ROOM/;
# a source file or header of a room may include the headers of its own room and of the rooms below
# it, never above. A header outside the rooms fails, and so does a source file outside src/ROOM/.
set -euo pipefail
root="$1"
declare -A rank=([run]=0 [stats]=0 [sweep]=1 [report]=2 [cli]=3)
inc_dir="$root/analysis/include/sasmc/analysis"
fail=0
while read -r h; do
  room="$(basename "$(dirname "$h")")"
  [ -n "${rank[$room]:-}" ] && [ "$(dirname "$(dirname "$h")")" = "$inc_dir" ] \
    || { echo "layering: $h is in no room (include/sasmc/analysis/{cli,report,sweep,stats,run}/)"; fail=1; }
done < <(find "$inc_dir" -name '*.hpp')
check() {  # FILE ROOM
  local f="$1" room="$2"
  while read -r o; do
    if [ -z "${rank[$o]:-}" ]; then
      echo "layering: $f includes a header of an unknown room \"$o\""; fail=1; continue
    fi
    if [ "${rank[$o]}" -gt "${rank[$room]}" ] || { [ "$o" != "$room" ] && [ "${rank[$o]}" -eq "${rank[$room]}" ]; }; then
      echo "layering: $f ($room) includes a header of $o: the rule is cli -> report -> sweep -> stats, run"
      fail=1
    fi
  done < <(grep -o '#include "sasmc/analysis/[a-z_]*/[a-z_]*\.hpp"' "$f" | sed 's/.*analysis\///; s/\/.*//')
  if grep -q '#include "sasmc/analysis/[a-z_]*\.hpp"' "$f"; then
    echo "layering: $f includes an analysis header outside the rooms"; fail=1
  fi
}
for room in cli report sweep stats run; do
  while read -r f; do check "$f" "$room"; done < <(find "$root/analysis/src/$room" "$inc_dir/$room" -name '*.cpp' -o -name '*.hpp')
done
n_flat="$(find "$root/analysis/src" -maxdepth 1 -name '*.cpp' | wc -l)"
[ "$n_flat" -eq 0 ] || { echo "layering: $n_flat source files in analysis/src itself, outside the rooms"; fail=1; }
[ "$fail" -eq 0 ] && echo "layering: ok"
exit "$fail"
