#!/usr/bin/env python3
"""The mutation table (tests/mutation/README.md).

For every mutant of core/include/sasmc/core/mutation.hpp, with SASMC_MUTANT set to it, runs against
the mutation build (tests/mutation/run.sh builds it):
  - `sasmc check --json` on the shipped scenarios: a check kills the mutant when its verdict on some
    (scenario, controller, loop) is "violated" where the unmutated build's is "holds", and a run
    that ends "diverged" or "step_budget" where the unmutated one is "ok" kills it too ("run");
  - the property suite (test_properties_theorems.cpp) at a fixed budget and seed: a failing property
    kills it;
  - for the "lanes" mutants (faults in the SIMD lane kernel alone), the lane kernel's identity tests
    (Lanes.* of test_lanes.cpp), the only checks that look at that kernel.
A mutant nothing kills "survived"; the equivalent ones are argued in EQUIVALENT below. The score is
killed / non-equivalent. Writes the markdown table and a JSON of the kills per check (read by
`sasmc check --json` for "shown able to fail").
"""
import argparse
import concurrent.futures
import datetime
import json
import os
import pathlib
import platform
import re
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = ["scenarios/paper-sim.toml", "scenarios/paper-experiment-rk4.toml", "scenarios/paper-experiment.toml",
             "scenarios/remark5-modification.toml"]
PROPERTIES = ("Theorem1.Bounds13And15:Theorem2.XiBall19AndLyapunov20:Theorem3.XiBall23AndPointwise24:"
              "Theorem5.XiBall43WithProjection:Theorem4.LyapunovEquality31:"
              "Modification42.ConditionsAndBound41InClosedLoop:Remark9.ConsistentReadingHolds")
RC_PARAMS = "max_success=20 seed=17 noshrink=1"
# The CI subset: one scenario, a few mutants across the parts (each must be killed there; z0_zero is
# not one: paper-sim starts with e(0) = ė(0) = 0, where (17) gives z(0) = 0 anyway).
SUBSET = ["s1_no_alpha1_h", "projection_adapts_27", "q_d_ddot_sign", "coriolis_no_q2_dot", "delay_dropped"]

# Mutants that cannot change any result, with the argument. A killed "equivalent" mutant is an error.
# Survivors with the reason no check catches them (not equivalent: they are gaps, stated in TABLE.md).
EXPLAINED = {
    "record_f_tilde_zero": "A gap, not an equivalence: the monitors take f̃ from the plant's report "
                           "(RealPlant::lumped_f_tilde) and compute V̇_s = ξᵀ(τ − Yβ − f̃) from it, so a report "
                           "of 0 makes (3) and the f̃ = 0 assumptions hold vacuously and the pointwise "
                           "inequalities stay identities. Catching it needs a measured derivative of V_s "
                           "(finite differences of the record) against (8), which friction's steep band "
                           "makes noisy at ΔT = 1 ms; not built.",
}

EQUIVALENT = {
    "s2_outer_lt": "At the outer edge ‖ξ‖ = (1 + ε2) φ_h the band's c3 = (‖ξ‖ − φ_h)/(ε2 φ_h) is 1 "
                   "and its value −(1 − c3) K_τs ξ − c3 h ξ/‖ξ‖ is the outer −h ξ/‖ξ‖: (22) is "
                   "continuous there, so < and <= differ only on that set (measure zero), and in "
                   "rounding there by a few ulps.",
    "s2_inner_lt": "At the inner edge ‖ξ‖ = φ_h, c3 = 0 and the band is −K_τs ξ, the inner value: "
                   "continuous, as for s2_outer_lt.",
}


def mutants():
    text = (ROOT / "core/include/sasmc/core/mutation.hpp").read_text()
    return [(m.group(1), m.group(2), m.group(3))
            for m in re.finditer(r'X\((\w+), "([^"]*)", "([^"]*)"\)', text)]


def run(cmd, env, timeout):
    t0 = time.time()
    try:
        p = subprocess.run(cmd, env=env, cwd=ROOT, capture_output=True, text=True, timeout=timeout)
        return p.returncode, p.stdout, p.stderr, time.time() - t0
    except subprocess.TimeoutExpired:
        return None, "", "timeout", time.time() - t0


def check_verdicts(build, scenario, env, tmp):
    out = pathlib.Path(tmp) / (pathlib.Path(scenario).stem + ".json")
    rc, _, err, _ = run([str(build / "analysis/sasmc"), "check", scenario, "--json", str(out)], env, 900)
    if rc is None:
        return None, "timeout"
    if rc not in (0, 1):
        return None, "exit %s: %s" % (rc, err.strip().splitlines()[-1] if err.strip() else "")
    d = json.loads(out.read_text())
    v = {}
    for r in d["results"]:
        key = (scenario, r["case"], r["mode"])
        v[key + ("run",)] = r["status"]
        for name, c in r["checks"].items():
            v[key + (name,)] = c["verdict"]
    return v, ""


def failing_tests(build, filt, env, tmp, tag):
    out = pathlib.Path(tmp) / ("gtest_%s.json" % tag)
    rc, _, err, secs = run([str(build / "tests/sasmc_mutation_tests"), "--gtest_filter=" + filt,
                            "--gtest_output=json:" + str(out)], env, 900)
    if rc is None:
        return ["(timeout)"]
    if not out.exists():
        return ["(crash, exit %s)" % rc]
    d = json.loads(out.read_text())
    failed = []
    for suite in d.get("testsuites", []):
        for t in suite.get("testsuite", []):
            if t.get("failures"):
                failed.append(suite["name"] + "." + t["name"])
    if rc != 0 and not failed:
        failed.append("(exit %s)" % rc)
    return failed


def evaluate(build, name, part, scenarios, with_tests, baseline):
    env = dict(os.environ, SASMC_MUTANT=name, RC_PARAMS=RC_PARAMS)
    kills = []  # (killer, where)
    t0 = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        if part != "lanes":
            for s in scenarios:
                v, why = check_verdicts(build, s, env, tmp)
                if v is None:
                    kills.append(("run", "%s: sasmc check %s" % (s, why)))
                    continue
                for key, verdict in v.items():
                    base = baseline.get(key)
                    if key[3] == "run":
                        if base == "ok" and verdict != "ok":
                            kills.append(("run", "%s %s %s: %s" % (key[0], key[1], key[2], verdict)))
                    elif base == "holds" and verdict == "violated":
                        kills.append((key[3], "%s %s %s" % (key[0], key[1], key[2])))
            if with_tests:
                kills += [(t, "property suite") for t in failing_tests(build, PROPERTIES, env, tmp, name)]
        elif with_tests:
            kills += [(t, "lane identity tests") for t in failing_tests(build, "Lanes.*", env, tmp, name)]
    return name, kills, time.time() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=str(ROOT / "build-mut"))
    ap.add_argument("--subset", action="store_true", help="CI: the SUBSET mutants on paper-sim.toml, checks only")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--out", default=str(ROOT / "tests/mutation/TABLE.md"))
    ap.add_argument("--kills-json", default=str(ROOT / "tests/mutation/kills.json"))
    ap.add_argument("--only", help="comma-separated mutants (default: all)")
    a = ap.parse_args()
    build = pathlib.Path(a.build)
    all_m = mutants()
    names = [m[0] for m in all_m]
    chosen = SUBSET if a.subset else (a.only.split(",") if a.only else names)
    for c in chosen:
        if c not in names:
            sys.exit("table.py: mutant \"%s\" is not in mutation.hpp; expected one of %s" % (c, ", ".join(names)))
    scenarios = SCENARIOS[:1] if a.subset else SCENARIOS
    with_tests = not a.subset
    t_start = time.time()

    # The unmutated build: the reference verdicts; its own property suite must pass.
    env0 = dict(os.environ, SASMC_MUTANT="none", RC_PARAMS=RC_PARAMS)
    baseline = {}
    with tempfile.TemporaryDirectory() as tmp:
        for s in scenarios:
            v, why = check_verdicts(build, s, env0, tmp)
            if v is None:
                sys.exit("table.py: the unmutated mutation build fails on %s: %s" % (s, why))
            baseline.update(v)
        if with_tests:
            bad = failing_tests(build, PROPERTIES + ":Lanes.*", env0, tmp, "none")
            if bad:
                sys.exit("table.py: the unmutated mutation build fails its own tests: %s" % ", ".join(bad))
    n_holds = sum(1 for k, v in baseline.items() if k[3] != "run" and v == "holds")
    print("baseline: %d scenario(s), %d verdicts 'holds' to break" % (len(scenarios), n_holds), flush=True)

    info = {m[0]: m for m in all_m}
    results = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        futs = [ex.submit(evaluate, build, n, info[n][1], scenarios, with_tests, baseline) for n in chosen]
        for f in concurrent.futures.as_completed(futs):
            n, kills, secs = f.result()
            results[n] = kills
            print("  %-28s %-9s %5.1f s  %s" % (n, "killed" if kills else "survived", secs,
                                             kills[0][0] + " (" + kills[0][1] + ")" if kills else ""), flush=True)

    rows, killed, equivalent, problems = [], 0, 0, []
    per_check = {}
    for n in chosen:
        kills = results[n]
        distinct = []
        for k, _ in kills:
            if k not in distinct:
                distinct.append(k)
        for k in distinct:
            per_check.setdefault(k, []).append(n)
        if kills:
            killed += 1
            if n in EQUIVALENT:
                problems.append("%s is listed as equivalent but was killed by %s" % (n, distinct[0]))
            state = "killed"
            by = "`%s` (%s); %d kills by %d checks: %s" % (distinct[0], kills[0][1], len(kills), len(distinct),
                                                           ", ".join("`%s`" % d for d in distinct[:6]) +
                                                           (", ..." if len(distinct) > 6 else ""))
        elif n in EQUIVALENT:
            equivalent += 1
            state = "equivalent"
            by = EQUIVALENT[n]
        elif n in EXPLAINED:
            state = "**survived** (explained)"
            by = EXPLAINED[n]
        else:
            state = "**survived**"
            by = "nothing failed"
            problems.append("%s survived" % n)
        rows.append("| `%s` | %s | %s | %s | %s |" % (n, info[n][1], info[n][2], state, by))
    non_eq = len(chosen) - equivalent
    score = killed / non_eq if non_eq else 1.0
    secs = time.time() - t_start

    if a.subset:
        print("subset: %d of %d killed on %s" % (killed, len(chosen), scenarios[0]))
        if problems:
            sys.exit("table.py: " + "; ".join(problems))
        return
    lines = [
        "# Mutation table (generated by tests/mutation/run.sh; do not edit)",
        "",
        "Generated %s on %s (%s), %d jobs, %.0f s for the runs (the build not included)."
        % (datetime.date.today().isoformat(), platform.node() or "?", platform.processor() or platform.machine(),
           a.jobs, secs),
        "Killers: `sasmc check --json` on %s (a verdict `holds` in the unmutated build that becomes `violated`, or "
        "a run that no longer ends ok: `run`), the property suite with RC_PARAMS=\"%s\", and for the lane "
        "kernel's mutants its identity tests `Lanes.*`." % (", ".join("`%s`" % s for s in scenarios), RC_PARAMS),
        "",
        "**Mutation score: %d killed of %d non-equivalent = %.1f %%** (%d mutants, %d argued equivalent)."
        % (killed, non_eq, 100.0 * score, len(chosen), equivalent),
        "",
        "| mutant | part | fault | result | killed by (first; count) or argument |",
        "|---|---|---|---|---|",
    ] + rows + [""]
    if problems:
        lines += ["Open: " + "; ".join(problems), ""]
    pathlib.Path(a.out).write_text("\n".join(lines))
    pathlib.Path(a.kills_json).write_text(json.dumps(
        {"generated": datetime.date.today().isoformat(), "score": round(score, 4), "killed": killed,
         "non_equivalent": non_eq, "table": "tests/mutation/TABLE.md",
         "kills": {k: sorted(v) for k, v in sorted(per_check.items())}}, indent=1) + "\n")
    print("mutation score %.1f %% (%d / %d); table in %s" % (100.0 * score, killed, non_eq, a.out))
    for p in problems:
        print("  " + p)
    if problems:
        sys.exit(1)


if __name__ == "__main__":
    main()
