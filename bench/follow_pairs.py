#!/usr/bin/python3
"""Following a moved sensor with every pair and with candidate pairs.

A ring of N sensors at uniform random angles turns at one turn per 210
samples under a light at one side (sensor i reads exp(2 (cos(heading + a_i)
- 1)) plus white noise 0.1, as tests/core/robust_method_test.cpp's ring);
after 6,000 samples sensor N / 3 slides 1 rad round the ring. The robust
method (Khepera preset, following changes) estimates it with `pairs="all"`
and with `pairs="nearest K"`; printed per seed: the Procrustes error against
the layout before the move at 6,000 samples, against the layout after it
3,000 samples later, and the ordered pairs a change restarted.
docs/method.md ("Following a changed body") quotes its output.

Usage: bench/follow_pairs.py build/python [--sensors N] [--nearest K] [--seeds S]
"""
import argparse
import sys

import numpy as np


def ring(n, seed, move_at=6000, samples=9000, period=210.0, move=1.0):
    random = np.random.default_rng(seed)
    angles = random.uniform(0.0, 2.0 * np.pi, n)
    after = angles.copy()
    after[n // 3] += move
    heading = 2.0 * np.pi * np.arange(1, samples + 1) / period
    layout = np.where(np.arange(samples)[:, None] < move_at, angles[None, :], after[None, :])
    rows = np.exp(2.0 * (np.cos(heading[:, None] + layout) - 1.0))
    rows += random.normal(0.0, 0.1, rows.shape)
    circle = lambda a: np.column_stack([np.cos(a), np.sin(a)])
    return rows, circle(angles), circle(after)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("python_dir")
    parser.add_argument("--sensors", type=int, default=24)
    parser.add_argument("--nearest", type=int, default=6)
    parser.add_argument("--seeds", type=int, default=5)
    args = parser.parse_args()
    sys.path.insert(0, args.python_dir)
    import bodyschema

    move_at = 6000
    for pairs in ("all", args.nearest):
        print("pairs %s:" % (pairs if pairs == "all" else "nearest %d" % pairs))
        errors, caught = [], 0
        for seed in range(1, args.seeds + 1):
            rows, before, after = ring(args.sensors, seed, move_at)
            estimator = bodyschema.Estimator(args.sensors, "khepera", method="robust", pairs=pairs)
            estimator.add_samples(rows[:move_at])
            error_before = bodyschema.procrustes_error(before, estimator.snapshot()["positions"])
            estimator.add_samples(rows[move_at:])
            snapshot = estimator.snapshot()
            error_after = bodyschema.procrustes_error(after, snapshot["positions"])
            restarted = int(np.count_nonzero(snapshot["restart_count"]))
            errors.append((error_before, error_after))
            caught += restarted > 0
            print("  seed %d: before the move %.3f, 3,000 samples after it %.3f, %d ordered pairs "
                  "restarted" % (seed, error_before, error_after, restarted))
        before, after = np.mean(errors, axis=0)
        print("  mean: before %.3f, after %.3f; a restart in %d of %d runs"
              % (before, after, caught, len(errors)))


if __name__ == "__main__":
    main()
