#!/usr/bin/python3
"""The robust method beside the paper's, on the simulator's scenarios.

Simulates the rotation, motion and quadruped cases (khepera-rotate at 0.5, 0.75, 1, 1.5
and 2 times its turn period and with noise sigma 0.4; khepera-random, -avoid,
-follow; quadruped-walk at 10,000 and 40,000 steps) for seeds 1..N, runs
`bodyschema estimate --truth` with `--method paper` and `--method robust` (the
preset only, nothing else), and prints the mean Procrustes error and e_r over
the seeds of each, with their ratio. docs/results.md and docs/method.md quote
its output.

With --sweeps PYTHON_DIR (build/python: the module), it instead estimates
synthetic sweeps (six sinusoids of 40-400 samples sweeping across 12 uniform
random sensors from turning (2D) or random (3D) directions, white noise 0.3,
10,000 samples) with both methods through the Python module, and classical
MDS of the robust method's dissimilarities beside them.

Usage: bench/robust_method.py BODYSCHEMA [--seeds N] [--work DIR] [--jobs J]
       bench/robust_method.py BODYSCHEMA --sweeps build/python [--seeds N]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
from concurrent.futures import ThreadPoolExecutor

MODELS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "models")

# name, scenario, steps, turn-period factor, noise, preset
CASES = [
    ("rotate", "khepera-rotate", 10000, 1.0, None, "khepera"),
    ("rotate x0.5", "khepera-rotate", 10000, 0.5, None, "khepera"),
    ("rotate x0.75", "khepera-rotate", 10000, 0.75, None, "khepera"),
    ("rotate x1.5", "khepera-rotate", 10000, 1.5, None, "khepera"),
    ("rotate x2", "khepera-rotate", 10000, 2.0, None, "khepera"),
    ("rotate noise 0.4", "khepera-rotate", 10000, 1.0, 0.4, "khepera"),
    ("random", "khepera-random", 10000, None, None, "khepera"),
    ("avoid", "khepera-avoid", 10000, None, None, "khepera"),
    ("follow", "khepera-follow", 10000, None, None, "khepera"),
    ("quadruped 10k", "quadruped-walk", 10000, None, None, "quadruped"),
    ("quadruped 40k", "quadruped-walk", 40000, None, None, "quadruped"),
]


def scenario_file(work, scenario, factor):
    """The built-in scenario with its turn period scaled (models by absolute path)."""
    with open(os.path.join(MODELS, "scenarios", scenario + ".json")) as f:
        spec = json.load(f)
    spec["models"] = [os.path.abspath(os.path.join(MODELS, m)) for m in spec["models"]]
    spec["behaviour"]["turn_period"] *= factor
    path = os.path.join(work, "%s-x%g.json" % (scenario, factor))
    with open(path, "w") as f:
        json.dump(spec, f)
    return path


def run_case(binary, work, case, seed):
    name, scenario, steps, factor, noise, preset = case
    tag = re.sub(r"[^a-z0-9.]+", "_", name) + "-%d" % seed
    rec, truth = os.path.join(work, tag + ".csv"), os.path.join(work, tag + ".truth.csv")
    if not os.path.exists(rec):
        source = scenario if factor in (None, 1.0) else scenario_file(work, scenario, factor)
        command = [binary, "simulate", source, "--steps", str(steps), "--seed", str(seed),
                   "-o", rec, "--truth", truth]
        if noise is not None:
            command += ["--noise", str(noise)]
        subprocess.run(command, check=True, capture_output=True)
    errors = {}
    for method in ("paper", "robust"):
        out = subprocess.run([binary, "estimate", rec, "--preset", preset, "--truth", truth,
                              "--method", method], check=True, capture_output=True,
                             text=True).stdout
        procrustes = float(re.search(r"procrustes error: (\S+)", out).group(1))
        relative = float(re.search(r"e_r \(eq\. 8\): (\S+)", out).group(1))
        errors[method] = (procrustes, relative)
    return errors


def sweep(layout, rows, seed, speed, turn=2000.0):
    """Rows x sensors: the signal s(t - speed * (p_i . u(t))) plus white noise 0.3."""
    import numpy as np
    rng = np.random.default_rng(seed)
    t = np.arange(rows)[:, None]
    if layout.shape[1] == 2:
        angle = 2 * np.pi * t / turn
        direction = np.concatenate([np.cos(angle), np.sin(angle)], axis=1)
    else:
        block = (t[:, 0] // (turn / 8)).astype(int)
        directions = rng.normal(size=(block.max() + 1, 3))
        directions /= np.linalg.norm(directions, axis=1, keepdims=True)
        direction = directions[block]
    delay = speed * (direction @ layout.T)
    phase = rng.uniform(0, 2 * np.pi, 6)
    omega = 2 * np.pi / rng.uniform(40, 400, 6)
    signal = sum(np.sin(w * (t - delay) + p) for w, p in zip(omega, phase))
    return signal + rng.normal(scale=0.3, size=signal.shape)


def sweeps(python_dir, seeds):
    import sys
    import numpy as np
    sys.path.insert(0, python_dir)
    import bodyschema

    def classical(d, dim):
        n = len(d)
        j = np.eye(n) - 1.0 / n
        values, vectors = np.linalg.eigh(-0.5 * j @ (d ** 2) @ j)
        return vectors[:, -dim:] * np.sqrt(np.maximum(values[-dim:], 0))

    print("%-28s %8s %8s %20s" % ("sweep", "paper", "robust", "robust D, classical"))
    for dim in (2, 3):
        for speed in (10.0, 30.0, 80.0):
            errors = {"paper": [], "robust": [], "classical": []}
            for seed in range(1, seeds + 1):
                layout = np.random.default_rng(seed).uniform(-1, 1, size=(12, dim))
                samples = sweep(layout, 10000, seed, speed)
                for method in ("paper", "robust"):
                    estimator = bodyschema.Estimator(12, "khepera", dim=dim, method=method)
                    estimator.add_samples(samples)
                    snapshot = estimator.snapshot()
                    errors[method].append(bodyschema.procrustes_error(layout, snapshot["positions"]))
                    if method == "robust":
                        errors["classical"].append(bodyschema.procrustes_error(
                            layout, classical(snapshot["dissimilarities"], dim)))
            print("%-28s %8.3f %8.3f %20.3f" % (
                "%dD, %g samples per unit" % (dim, speed), np.mean(errors["paper"]),
                np.mean(errors["robust"]), np.mean(errors["classical"])), flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bodyschema")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--work", default="robust-method-work")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--sweeps", metavar="PYTHON_DIR")
    args = parser.parse_args()
    if args.sweeps:
        sweeps(args.sweeps, args.seeds)
        return
    os.makedirs(args.work, exist_ok=True)
    print("%-18s %22s %22s %8s" % ("case", "paper: procrustes e_r", "robust: procrustes e_r",
                                    "ratio"))
    with ThreadPoolExecutor(args.jobs) as pool:
        for case in CASES:
            results = list(pool.map(lambda s: run_case(args.bodyschema, args.work, case, s),
                                    range(1, args.seeds + 1)))
            mean = {m: [statistics.mean(r[m][k] for r in results) for k in (0, 1)]
                    for m in ("paper", "robust")}
            print("%-18s %11.4f %10.4f %11.4f %10.4f %8.2f" % (
                case[0], mean["paper"][0], mean["paper"][1], mean["robust"][0],
                mean["robust"][1], mean["robust"][0] / mean["paper"][0]), flush=True)


if __name__ == "__main__":
    main()
