#!/usr/bin/python3
"""Which per-pair statistic of |t_j - t_i| suits arrival-time events?

Measures, with numpy and exact (sorted) statistics, the Procrustes error of
classical MDS on each statistic: the mean, the median, upper quantiles and the
maximum, each raw and fenced (values above 4 x the pair's median dropped),
on the Pyramic data set (far field, wild values left in, 2D against the
horizontal projection) and on synthetic skins (near field: touches on a
patch). Also Kruskal's stress-1 of the mean's and the 0.99 quantile's
embeddings, the criterion `--statistic auto` uses. docs/method.md and
docs/results.md quote its output.

Usage: bench/arrival_statistics.py [PYRAMIC_FOLDER] (default examples/pyramic)
"""
import os
import sys
import warnings

import numpy as np

warnings.filterwarnings("ignore")  # all-NaN slices of never-seen pairs


def read_arrivals(path):
    with open(path) as f:
        lines = [l for l in f if l.strip() and not l.startswith("#")]
    rows = [l.rstrip("\n").split(",") for l in lines[1:]]
    return np.array([[float(c) if c else np.nan for c in r[1:]] for r in rows]).T


def read_positions(path):
    with open(path) as f:
        lines = [l for l in f if l.strip() and not l.startswith("#")]
    return np.array([[float(c) for c in l.split(",")[1:]] for l in lines[1:]])


def procrustes(estimate, truth):
    """RMS error after the best rotation, mirror, translation and scale, over the RMS radius."""
    x, y = estimate - estimate.mean(0), truth - truth.mean(0)
    u, s, vt = np.linalg.svd(x.T @ y)
    fitted = s.sum() / np.sum(x * x) * x @ (u @ vt)
    return np.linalg.norm(y - fitted) / np.linalg.norm(y)


def classical_mds(d, dim):
    n = len(d)
    j = np.eye(n) - 1.0 / n
    w, v = np.linalg.eigh(-0.5 * j @ (d ** 2) @ j)
    top = np.argsort(w)[::-1][:dim]
    return v[:, top] * np.sqrt(np.maximum(w[top], 0))


def stress(d, x):
    e = np.linalg.norm(x[:, None] - x[None], axis=-1)
    iu = np.triu_indices(len(d), 1)
    return np.sqrt(((e - d)[iu] ** 2).sum() / (d[iu] ** 2).sum())


def statistic(pairs, name, fenced):
    if fenced:
        pairs = np.where(pairs <= 4 * np.nanmedian(pairs, -1, keepdims=True), pairs, np.nan)
    if name == "mean":
        d = np.nanmean(pairs, -1)
    elif name == "max":
        d = np.nanmax(pairs, -1)
    else:
        d = np.nanquantile(pairs, float(name[1:]), axis=-1)
    d = np.nan_to_num(d)
    np.fill_diagonal(d, 0)
    return d


def skin(rng, taxels, touches, sigma, missing):
    layout = rng.random((taxels, 2))
    touch = rng.random((touches, 2))
    times = np.linalg.norm(layout[:, None] - touch[None], axis=-1) + rng.random(touches)[None] * 5
    times += sigma * rng.standard_normal(times.shape)
    times[rng.random(times.shape) < missing] = np.nan
    return layout, times


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else os.path.join("examples", "pyramic")
    pyramic = read_arrivals(os.path.join(folder, "arrivals.csv"))
    truth_xy = read_positions(os.path.join(folder, "calibrated_xy.csv"))
    rng = np.random.default_rng(1)
    cases = [("Pyramic 2D (far field)", truth_xy, pyramic)]
    for taxels, touches, sigma, missing in [(30, 500, 0.01, 0.2), (64, 2000, 0.01, 0.2),
                                            (16, 400, 0.02, 0.1)]:
        layout, times = skin(rng, taxels, touches, sigma, missing)
        cases.append((f"skin {taxels} taxels, {touches} touches", layout, times))
    names = ["mean", "q0.5", "q0.75", "q0.9", "q0.95", "q0.99", "max"]
    print("| data | " + " | ".join(names) + " | stress mean / q0.99 (fenced) |")
    print("|---|" + "---|" * (len(names) + 1))
    for fenced in (False, True):
        for label, truth, times in cases:
            pairs = np.abs(times[:, None] - times[None])
            cells = []
            for name in names:
                cells.append("%.4f" % procrustes(classical_mds(statistic(pairs, name, fenced), 2), truth))
            extra = ""
            if fenced:
                mean, upper = statistic(pairs, "mean", True), statistic(pairs, "q0.99", True)
                extra = "%.3f / %.3f" % (stress(mean, classical_mds(mean, 2)),
                                         stress(upper, classical_mds(upper, 2)))
            print(f"| {label}{', fenced' if fenced else ''} | " + " | ".join(cells) + f" | {extra} |")


if __name__ == "__main__":
    main()
