#!/usr/bin/env bash
# The nightly gate: compare catches a divergence-rate rise and refuses what it cannot compare;
# merge and --resume refuse a changed base scenario; Ctrl-C stops a sweep with a resumable store;
# command-line errors name the nearest option or command, `help` and `-` for standard output work.
set -uo pipefail
sasmc="$1"; dir="$2"; work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
expect_rc() {  # expect_rc RC FILE REGEX COMMAND...: exit code and a line of the output
  local want="$1" out="$2" regex="$3"; shift 3
  "$@" > "$out" 2>&1; local rc=$?
  [ "$rc" -eq "$want" ] || { cat "$out"; fail "$* exited $rc, expected $want"; }
  grep -Eq -- "$regex" "$out" || { cat "$out"; fail "$*: no line matching '$regex'"; }
}

# Item 1: a divergence-rate rise is a regression.
"$sasmc" sweep "$dir/gate_base.toml" --db "$work/base.db" --quiet >/dev/null || fail "sweep gate_base"
"$sasmc" sweep "$dir/gate_delay2.toml" --db "$work/delay2.db" --quiet >/dev/null || fail "sweep gate_delay2"
expect_rc 0 "$work/same.txt" "no regression" "$sasmc" compare "$work/base.db" "$work/base.db"
expect_rc 2 "$work/diff.txt" "sasmc: error: .*stores of different sweeps" "$sasmc" compare "$work/base.db" "$work/delay2.db"
grep -q "sweep hash" "$work/diff.txt" || fail "the differences are not named"
expect_rc 1 "$work/delay2.txt" "SASMC II +diverged +0/8 +8/8 .*REGRESSION" \
  "$sasmc" compare "$work/base.db" "$work/delay2.db" --allow-different-sweeps
grep -q "different sweeps (--allow-different-sweeps)" "$work/delay2.txt" || fail "the differences are not printed first"
grep -q "SASMC II: REGRESSION: no run with status ok" "$work/delay2.txt" || fail "no ok runs is not a regression"
expect_rc 2 "$work/alpha.txt" "sasmc: error: --alpha = 2: expected a significance level in \(0, 0.5\]" \
  "$sasmc" compare "$work/base.db" "$work/base.db" --alpha 2
"$sasmc" sweep "$dir/gate_one.toml" --db "$work/one.db" --quiet >/dev/null || fail "sweep gate_one"
expect_rc 2 "$work/missing.txt" "controllers not in both stores: SSMC II \(not in .*one.db\)" \
  "$sasmc" compare "$work/base.db" "$work/one.db" --allow-different-sweeps
expect_rc 0 "$work/missing_ok.txt" "not compared \(--allow-missing\): SSMC II" \
  "$sasmc" compare "$work/base.db" "$work/one.db" --allow-different-sweeps --allow-missing
expect_rc 2 "$work/trend.txt" "sasmc: error: report --db .*a store of another sweep" \
  "$sasmc" report --db "$work/delay2.db" --db "$work/base.db" --out "$work/trend"

# Item 2: the store keeps the base scenario; a changed base is another sweep.
mkdir -p "$work/edit"
cp "$dir/../../scenarios/paper-sim.toml" "$work/edit/base.toml"
sed 's#^base = .*#base = "base.toml"#' "$dir/gate_base.toml" > "$work/edit/sweep.toml"
"$sasmc" sweep "$work/edit/sweep.toml" --shard 0/2 --db "$work/s0.db" --quiet >/dev/null || fail "shard 0"
"$sasmc" export "$work/s0.db" --json "$work/s0.json"
grep -q '"base_text": "# The simulation of section 6-4' "$work/s0.json" || fail "the store does not keep the base scenario's text"
sed -i 's/^payload = 0.0 /payload = 0.5 /' "$work/edit/base.toml"
"$sasmc" sweep "$work/edit/sweep.toml" --shard 1/2 --db "$work/s1.db" --quiet >/dev/null || fail "shard 1"
expect_rc 2 "$work/merge.txt" "sasmc: error: merge: shard store .*s1.db.*base scenario .*changed between the shards" \
  "$sasmc" merge "$work/merged.db" "$work/s0.db" "$work/s1.db"
[ ! -e "$work/merged.db" ] || fail "merge wrote an output after refusing"
expect_rc 2 "$work/resume.txt" "sasmc: error: --resume .*s0.db.*the base scenario .*base.toml changed since the store was created" \
  "$sasmc" sweep "$work/edit/sweep.toml" --shard 0/2 --db "$work/s0.db" --resume --quiet

# Item 6: Ctrl-C finishes the samples in flight, marks the store and prints the --resume command.
resume="$dir/resume.toml"
"$sasmc" sweep "$resume" --db "$work/full.db" --quiet --threads 2 >/dev/null || fail "full sweep"
"$sasmc" export "$work/full.db" --csv "$work/full.csv"
for presses in 1 2; do
  rm -f "$work/int.db"*
  "$sasmc" sweep "$resume" --db "$work/int.db" --quiet --threads 2 --batch 4 >"$work/int.out" 2>"$work/int.err" &
  pid=$!
  sleep 0.8
  for ((k = 0; k < presses; ++k)); do kill -INT "$pid" 2>/dev/null; sleep 0.01; done
  wait "$pid"; rc=$?
  [ "$rc" -eq 130 ] || { cat "$work/int.err"; fail "Ctrl-C x$presses: exit $rc, expected 130 (the sweep may have ended first)"; }
  if [ "$presses" -eq 1 ]; then
    grep -q "sweep interrupted: .* is marked interrupted. Continue it with:" "$work/int.err" || { cat "$work/int.err"; fail "no resume hint"; }
    grep -q -- "sasmc sweep $resume --db $work/int.db --resume" "$work/int.err" || { cat "$work/int.err"; fail "not the exact --resume command"; }
    "$sasmc" export "$work/int.db" --json "$work/int.json"
    grep -q '"status": "interrupted"' "$work/int.json" || fail "the store is not marked interrupted"
  fi
  "$sasmc" sweep "$resume" --db "$work/int.db" --resume --quiet --threads 1 >/dev/null || fail "resume after Ctrl-C x$presses"
  "$sasmc" export "$work/int.db" --csv "$work/int.csv"
  cmp -s "$work/full.csv" "$work/int.csv" || fail "Ctrl-C x$presses: resumed rows differ from the uninterrupted run"
  echo "Ctrl-C x$presses: exit 130, resumed store equals the uninterrupted run"
done
expect_rc 2 "$work/exists.txt" "sasmc: error: --db .*full.db = a file that already exists: expected .*--resume" \
  "$sasmc" sweep "$resume" --db "$work/full.db" --quiet

# Item 7: errors through sasmc: error:, with the nearest valid option or command.
expect_rc 2 "$work/typo1.txt" "^sasmc: error: .*--thread.*\(did you mean --threads\?\)" \
  "$sasmc" sweep "$resume" --db "$work/x.db" --thread 1
expect_rc 2 "$work/typo2.txt" "^sasmc: error: .*--dbb.*\(did you mean --db\?\)" "$sasmc" sweep "$resume" --dbb "$work/x.db"
expect_rc 2 "$work/typo3.txt" "^sasmc: error: .*\(did you mean run\?\)" "$sasmc" runn "$resume"
expect_rc 0 "$work/help.txt" "--resume" "$sasmc" help sweep
expect_rc 0 "$work/help_all.txt" "reproduce" "$sasmc" help
expect_rc 2 "$work/help_bad.txt" "^sasmc: error: help = \"sweeep\": expected a command \(did you mean sweep\?\)" "$sasmc" help sweeep
(cd "$work" && "$sasmc" export base.db --csv - > stdout.csv) || fail "export --csv -"
head -1 "$work/stdout.csv" | grep -q "^sample,m_p_hat0,controller,status" || fail "export --csv - did not write the CSV to standard output"
[ ! -e "$work/-" ] || fail "export --csv - wrote a file named -"
# Item 3: failure limits mark runs failed_limit; summary and compare count the status.
"$sasmc" sweep "$dir/gate_limits.toml" --db "$work/limits.db" --quiet > "$work/limits_run.txt" || fail "sweep gate_limits"
grep -q "above a limit 16" "$work/limits_run.txt" || { cat "$work/limits_run.txt"; fail "the sweep does not count the runs above a limit"; }
"$sasmc" export "$work/limits.db" --csv "$work/limits.csv"
grep -q 'SASMC II,failed_limit,10,above its limit: eM\[2\] = [0-9.e-]* > 0.0001 (limits.eM\[2\])' "$work/limits.csv" \
  || { head -3 "$work/limits.csv"; fail "no failed_limit row naming the index, value and limit"; }
expect_rc 0 "$work/limits_sum.txt" "SASMC II +above limit +8/8 " "$sasmc" summary "$work/limits.db"
expect_rc 1 "$work/limits_cmp.txt" "SASMC II +failed_limit +0/8 +8/8 .*REGRESSION" \
  "$sasmc" compare "$work/base.db" "$work/limits.db" --allow-different-sweeps
expect_rc 2 "$work/bad_limit.txt" "^sasmc: error: .*unknown_limit.toml:9: limits.eX = \(unknown index\): expected an index of the store: L2_e, eM\[1\]" \
  "$sasmc" sweep "$dir/../sweeps_bad/unknown_limit.toml" --db "$work/never.db"
expect_rc 2 "$work/neg_limit.txt" "^sasmc: error: .*negative_limit.toml:9: limits.eM = -1.0" \
  "$sasmc" sweep "$dir/../sweeps_bad/negative_limit.toml" --db "$work/never.db"
[ ! -e "$work/never.db" ] || fail "a store was written for a bad sweep file"

# Item 4: summary's defaults: the paper's six indices and the estimate, with units, compact.
"$sasmc" summary "$work/base.db" > "$work/sum.txt" || fail "summary"
for m in "L2_e \[rad\]" "eM\[2\] \[rad\]" "eF\[1\] \[rad\]" "Lef\[2\] \[rad\]" "Lu\[1\] \[N\*m\]" "Ldu\[2\] \[N\*m\]" "mp_hat_final \[kg\]"; do
  grep -Eq "^SASMC II +$m " "$work/sum.txt" || { cat "$work/sum.txt"; fail "summary lacks $m"; }
done
grep -Eq "SASMC II +vs SSMC II " "$work/sum.txt" || fail "no SASMC II vs SSMC II pair"
! grep -Eq "^SSMC II +vs " "$work/sum.txt" || fail "pairs other than the SASMC/SSMC counterparts by default"
grep -q "Sensitivity: omitted below 100 samples (8 here)" "$work/sum.txt" || fail "sensitivity on 8 samples without a word"
grep -q "chatter: max_i L\[du_i\] > 5 x the max_i L\[du_i\] of each controller's run on the sweep's median plant (the base scenario with m_p_hat0 = 5.5" "$work/sum.txt" || fail "the chatter threshold is not the median plant's, with its origin"
# The paired table compares costs only: no "win" on mp_hat_final, whose SSMC II value is its initial
# estimate (SSMC II does not adapt), and the table says so.
! grep -Eq "SASMC II +vs SSMC II +mp_hat_final" "$work/sum.txt" || { cat "$work/sum.txt"; fail "mp_hat_final paired against a law that does not adapt"; }
grep -q "(not paired: mp_hat_final: an estimate of an adapted parameter, not a cost" "$work/sum.txt" || fail "the paired table does not say why mp_hat_final is left out"
grep -Eq "^SSMC II +mp_hat_final \[kg\] .*\(not adapted: the initial estimate\)" "$work/sum.txt" || fail "SSMC II's mp_hat_final is not marked as not adapted"
grep -Eq "^SASMC II +mp_hat_final \[kg\] .*not adapted" "$work/sum.txt" && fail "SASMC II's mp_hat_final marked as not adapted"
[ "$(wc -l < "$work/sum.txt")" -le 60 ] || fail "summary of 8 samples x 2 controllers has $(wc -l < "$work/sum.txt") lines (compact: 2 x 12 metric rows, 12 paired rows, 6 rates and headings: <= 60)"
expect_rc 2 "$work/chat.txt" "^sasmc: error: --chatter-threshold = -1: expected a threshold > 0" \
  "$sasmc" summary "$work/base.db" --chatter-threshold -1

# The chatter count with sensor noise (noise_std U[1e-5, 1e-4] rad on the noise-free paper-sim
# plant; SASMC II and SSMC II do not chatter on it) is not the noise's: at 5 x the noise-free
# nominal run's max_i L[du_i] (the threshold before) every run "chatters"; at the default (5 x the
# sweep's median plant's, with its noise) none does.
"$sasmc" sweep "$dir/noise_chatter.toml" --db "$work/noise.db" --quiet >/dev/null || fail "sweep noise_chatter"
"$sasmc" run "$dir/../../scenarios/paper-sim.toml" --json "$work/nominal.json" >/dev/null 2>&1
old_thr=$(python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(5*max(j['SASMC II']['Ldu']))" "$work/nominal.json") || fail "nominal run"
expect_rc 0 "$work/noise_old.txt" "^SASMC II +chatter > [0-9.e-]+ +16/16 " "$sasmc" summary "$work/noise.db" --chatter-threshold "$old_thr"
expect_rc 0 "$work/noise_sum.txt" "^SASMC II +chatter > [0-9.]+ +0/16 " "$sasmc" summary "$work/noise.db" --json "$work/noise.json"
grep -Eq "^SSMC II +chatter > [0-9.]+ +0/16 " "$work/noise_sum.txt" || { cat "$work/noise_sum.txt"; fail "SSMC II chatters by the noise"; }
grep -q "median plant (the base scenario with noise_std = 5.5e-05" "$work/noise_sum.txt" || fail "the threshold does not say it has the sweep's noise"
python3 - "$work/noise.json" <<'PY' || fail "summary --json does not carry the threshold and its origin"
import json, sys
j = json.load(open(sys.argv[1]))
c = j["chatter_threshold"]
assert c["origin"] == "median plant" and c["factor"] == 5, c
assert abs(c["per_controller"]["SASMC II"] - j["rates"]["SASMC II"]["chatter_threshold"]) == 0, c
assert j["rates"]["SASMC II"]["chatter"]["k"] == 0, j["rates"]
PY

# Item 9 is tests/test_log_csv.cpp (LogReader.RejectedLogsLeakNoDescriptor).
echo "nightly gate: ok"
