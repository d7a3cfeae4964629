#!/usr/bin/python3
"""Every method beside the signal-similarity peer, on the simulator's scenarios.

For each case and seed: simulates the recording (10,000 steps), runs
`bodyschema estimate --truth` with the preset only and --method paper, robust
similarity and fused, and, with --peer, the peer script (a signal-similarity map:
sqrt(1 - r) of 5-sample smoothed signals, then classical MDS or Isomap) on the
same recording, scored with the module's Procrustes error (truth projected to
the estimate's dimension). Prints the mean Procrustes error over the seeds per
case and method, one table; docs/results.md quotes it.

Usage: bench/cues.py BODYSCHEMA --python build/python [--peer similarity_map.py]
                     [--seeds 11-15] [--work DIR] [--jobs J] [--cases a,b]
                     [--methods paper,fused] [--pairs "all,nearest 16"]
                     [--estimate-args "--smoothing 3"]
A run that gives no positions, or places fewer than three sensors (whose
errors are not defined), scores 1. The large skin (32 x 32 taxels, three
fingers; about a minute an estimate) runs only when --cases names it.
--pairs runs each method with each of estimate's --pairs modes, side by
side (a column per method and mode).
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from robust_method import scenario_file  # noqa: E402  the scaled-turn scenario files

# name, scenario, turn-period factor, preset[, simulate's extra arguments]
CASES = [
    ("khepera-rotate", "khepera-rotate", 1.0, "khepera"),
    ("rotate x0.5", "khepera-rotate", 0.5, "khepera"),
    ("rotate x2", "khepera-rotate", 2.0, "khepera"),
    ("khepera-random", "khepera-random", None, "khepera"),
    ("khepera-avoid", "khepera-avoid", None, "khepera"),
    ("khepera-follow", "khepera-follow", None, "khepera"),
    ("quadruped-walk", "quadruped-walk", None, "quadruped"),
    ("skin-stroke", "skin-stroke", None, "khepera"),
    ("skin-stroke-binary", "skin-stroke-binary", None, "khepera"),
]
LARGE_CASES = [
    ("skin 32x32 x3", "skin-stroke-binary", None, "khepera",
     ["--taxels", "32x32", "--fingers", "3"]),
]
METHODS = ("paper", "robust", "similarity", "fused")
FAILED = 1.0  # the score of a run that gave no positions (a collapsed layout's)


def peer_error(args, rec, truth, how, dim):
    import numpy as np
    import bodyschema
    out = rec + ".peer-%s.csv" % how
    subprocess.run(["/usr/bin/python3", args.peer, rec, out, how, "5", "8", str(dim)],
                   check=True, capture_output=True)
    estimate = np.loadtxt(out, delimiter=",", skiprows=1, usecols=range(1, dim + 1), ndmin=2)
    true = np.loadtxt(truth, delimiter=",", skiprows=1, usecols=(1, 2, 3))
    return bodyschema.procrustes_error(bodyschema.truth_for_estimate(true, dim), estimate)


def column(method, pairs):
    return method if pairs == "all" else method + " " + pairs


def run_case(args, case, seed):
    name, scenario, factor, preset = case[:4]
    extra = case[4] if len(case) > 4 else []
    tag = re.sub(r"[^a-z0-9.]+", "_", name) + "-%d" % seed
    rec, truth = os.path.join(args.work, tag + ".csv"), os.path.join(args.work, tag + ".truth.csv")
    if not os.path.exists(rec):
        source = scenario if factor in (None, 1.0) else scenario_file(args.work, scenario, factor)
        subprocess.run([args.binary, "simulate", source, "--steps", "10000", "--seed", str(seed),
                        "-o", rec, "--truth", truth] + extra, check=True, capture_output=True)
    errors = {}
    for method in args.methods:
        for pairs in args.pairs:
            run = subprocess.run([args.binary, "estimate", rec, "--preset", preset, "--truth",
                                  truth, "--method", method, "--pairs"] + pairs.split() +
                                 args.estimate_args.split() + ["-o", "/dev/null"],
                                 capture_output=True, text=True)
            # no positions at all (every pair unknown: exit 1), or fewer than three sensors
            # placed (errors not defined), scores as a collapsed layout, 1
            found = re.search(r"procrustes error: (\S+)", run.stdout)
            errors[column(method, pairs)] = (float(found.group(1))
                                             if run.returncode == 0 and found else FAILED)
    if args.peer:
        dim = 3 if preset == "quadruped" else 2
        for how in ("mds", "isomap"):
            errors["peer " + how] = peer_error(args, rec, truth, how, dim)
    return name, errors


def seeds(text):
    first, _, last = text.partition("-")
    return range(int(first), int(last or first) + 1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("binary")
    parser.add_argument("--python", required=True, help="the module's folder (build/python)")
    parser.add_argument("--peer", help="the signal-similarity peer script, run beside")
    parser.add_argument("--seeds", default="11-15")
    parser.add_argument("--work", default="/tmp/bodyschema-cues")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--cases", help="comma-separated case names (default: all but the "
                        "large skin)")
    parser.add_argument("--methods", default=",".join(METHODS),
                        help="comma-separated methods (default: all four)")
    parser.add_argument("--pairs", default="all",
                        help="comma-separated --pairs modes of estimate (default: all)")
    parser.add_argument("--estimate-args", default="",
                        help="more options for every estimate, e.g. \"--smoothing 3\" (with "
                        "--methods that take them)")
    args = parser.parse_args()
    args.methods = args.methods.split(",")
    args.pairs = args.pairs.split(",")
    sys.path.insert(0, args.python)
    os.makedirs(args.work, exist_ok=True)
    cases = ([c for c in CASES + LARGE_CASES if c[0] in args.cases.split(",")] if args.cases
             else CASES)
    jobs = [(case, seed) for case in cases for seed in seeds(args.seeds)]
    with ThreadPoolExecutor(args.jobs) as pool:
        results = list(pool.map(lambda job: run_case(args, *job), jobs))
    columns = ([column(m, p) for m in args.methods for p in args.pairs] +
               (["peer mds", "peer isomap"] if args.peer else []))
    print("| case | " + " | ".join(columns) + " |")
    print("|---" * (len(columns) + 1) + "|")
    for case in cases:
        rows = [errors for name, errors in results if name == case[0]]
        means = [statistics.mean(r[c] for r in rows) for c in columns]
        failed = [sum(1 for r in rows if r[c] is FAILED) for c in columns]
        best = min(means)
        cells = [("**%.3f**" if m == best else "%.3f") % m + (" (%d failed)" % f if f else "")
                 for m, f in zip(means, failed)]
        print("| %s | %s |" % (case[0], " | ".join(cells)))
    options = "presets and " + args.estimate_args if args.estimate_args else "presets only"
    print("\nProcrustes error at 10,000 steps, mean of seeds %s, %s; a run that gave no "
          "positions counts as 1." % (args.seeds, options))


if __name__ == "__main__":
    main()
