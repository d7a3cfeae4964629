#!/usr/bin/python3
"""Body parts: every method's split beside the truth's bodies, on the simulator's scenarios.

For each scenario and seed: simulates the recording (the scenario's own length, or
--steps), runs
`bodyschema estimate --truth --parts` with the preset and each --method, and reads the
summary's "body parts: K" and, where the truth has bodies, its adjusted Rand index.
Prints, per scenario and method, how many runs found each number of parts and the mean
ARI (two-part scenarios); docs/results.md quotes it.

Usage: bench/parts.py BODYSCHEMA [--seeds 1-10] [--work DIR] [--jobs 2]
                      [--cases khepera-turret,turret-scan] [--methods paper,fused]
                      [--estimate-args "--num-parts 2"] [--steps 10000]
"""
import argparse
import collections
import os
import re
import statistics
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cues import seeds  # noqa: E402  "11-20" as a range

# name, scenario, preset, bodies in the model
CASES = [
    ("khepera-turret", "khepera-turret", "khepera", 2),
    ("turret-scan", "khepera-turret-scan", "khepera", 2),
    ("quadruped-two-part", "quadruped-two-part", "quadruped", 2),
    ("skin-two-patch", "skin-two-patch", "khepera", 2),
    ("khepera-rotate", "khepera-rotate", "khepera", 1),
    ("khepera-random", "khepera-random", "khepera", 1),
    ("khepera-avoid", "khepera-avoid", "khepera", 1),
    ("khepera-follow", "khepera-follow", "khepera", 1),
    ("quadruped-walk", "quadruped-walk", "quadruped", 1),
    ("skin-stroke", "skin-stroke", "khepera", 1),
    ("skin-stroke-binary", "skin-stroke-binary", "khepera", 1),
]
METHODS = ("paper", "robust", "similarity", "fused")


def run_case(args, case, seed):
    name, scenario, preset, _ = case
    length = "-%dsteps" % args.steps if args.steps else ""
    rec = os.path.join(args.work, "%s-%d%s.csv" % (name, seed, length))
    truth = rec[:-4] + ".truth.csv"
    if not os.path.exists(rec):
        steps = ["--steps", str(args.steps)] if args.steps else []
        subprocess.run([args.binary, "simulate", scenario, "--seed", str(seed), "-o", rec + ".part",
                        "--truth", truth] + steps, check=True, capture_output=True)
        os.replace(rec + ".part", rec)
    found = {}
    for method in args.methods:
        run = subprocess.run([args.binary, "estimate", rec, "--preset", preset, "--truth", truth,
                              "--method", method, "--parts", os.devnull, "-o", os.devnull] +
                             args.estimate_args.split(), capture_output=True, text=True)
        parts = re.search(r"^body parts: (\d+)", run.stdout, re.M)
        ari = re.search(r"adjusted Rand index (\S+)", run.stdout)
        found[method] = (int(parts.group(1)) if run.returncode == 0 and parts else None,
                         float(ari.group(1)) if ari else None)
    return name, found


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("binary")
    parser.add_argument("--seeds", default="1-10")
    parser.add_argument("--work", default="/tmp/bodyschema-parts")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--cases", help="comma-separated case names (default: all)")
    parser.add_argument("--methods", default=",".join(METHODS))
    parser.add_argument("--estimate-args", default="")
    parser.add_argument("--steps", type=int, help="steps per recording (default: the scenario's)")
    args = parser.parse_args()
    if args.steps is not None and args.steps < 1:
        parser.error(f"--steps {args.steps}: must be 1 or more")
    args.methods = args.methods.split(",")
    cases = [c for c in CASES if not args.cases or c[0] in args.cases.split(",")]
    os.makedirs(args.work, exist_ok=True)
    with ThreadPoolExecutor(args.jobs) as pool:
        results = list(pool.map(lambda cs: run_case(args, *cs),
                                [(c, s) for c in cases for s in seeds(args.seeds)]))
    print("| case | " + " | ".join(args.methods) + " |")
    print("|---|" + "---|" * len(args.methods))
    for name, _, _, bodies in cases:
        cells = []
        for method in args.methods:
            runs = [found[method] for case, found in results if case == name]
            counts = collections.Counter("failed" if p is None else p for p, _ in runs)
            cell = ", ".join("%s part%s x%d" % (k, "" if k == 1 else "s", v)
                             if k != "failed" else "failed x%d" % v
                             for k, v in sorted(counts.items(), key=str))
            aris = [a for _, a in runs if a is not None]
            if bodies > 1 and aris:
                cell += "; ARI %.2f" % statistics.mean(aris)
            cells.append(cell)
        print("| %s | %s |" % (name, " | ".join(cells)))


if __name__ == "__main__":
    main()
