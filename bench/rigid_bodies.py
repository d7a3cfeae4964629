#!/usr/bin/python3
"""Body parts' cuts on random light-sensor bodies: how often a rigid body is cut, and how
cheaply bodies of two and three parts are.

Each body: light sensors with random normals on the upper half sphere, each part tumbling at
random (per axis an angular velocity that forgets itself over about 50 samples, its standard
deviation drawn per body), the second and third parts turning on the first; a reading is
max(0, n . l) + 5% noise, l the light above seen from the part. From the readings' Pearson
correlations, as `estimate --parts` does (docs/method.md, "Body parts"): the partial
correlations (ridge 0.01), their links' share, and the best normalized cut of the spectral
sweep with three sensors or more a side. Prints, per kind of body, the best cut's range and
how many fall below the cut needed (0.45), the links' share's range and how many fall below
the share needed (0.25: there the spreads decide).
numpy only; the same generator as tests/core/part_cuts_test.cpp's, in numpy.

Usage: bench/rigid_bodies.py [--bodies 100] [--samples 6000] [--seed 1000]
"""
import argparse

import numpy as np

CUT_NEEDED, LINK_SHARE, RIDGE, SIDE = 0.45, 0.25, 0.01, 3


def rotation(w):
    angle = np.linalg.norm(w)
    if angle == 0.0:
        return np.eye(3)
    x, y, z = w / angle
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def tumbling(rng, samples, rate):
    keep = np.exp(-1.0 / 50.0)
    w, pose, poses = np.zeros(3), np.eye(3), []
    for _ in range(samples):
        w = keep * w + rng.normal(0.0, rate * np.sqrt(1 - keep * keep), 3)
        pose = pose @ rotation(w)
        poses.append(pose)
    return np.array(poses)


def body(rng, sizes, samples):
    poses = [tumbling(rng, samples, rng.uniform(0.02, 0.06)) for _ in sizes]
    columns = []
    for p, m in enumerate(sizes):
        normals = rng.normal(size=(m, 3))
        normals[:, 2] = np.abs(normals[:, 2])
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        whole = poses[0] if p == 0 else np.einsum("tij,tjk->tik", poses[0], poses[p])
        light = whole[:, 2, :]  # (0, 0, 1) in the part's frame
        columns.append(np.maximum(0.0, light @ normals.T) + 0.05 * rng.normal(size=(samples, m)))
    return np.hstack(columns)


def partial_correlations(x):
    z = x - x.mean(0)
    z /= np.linalg.norm(z, axis=0)
    values, vectors = np.linalg.eigh(z.T @ z)
    inverse = vectors @ np.diag(1.0 / (np.maximum(values, 0.0) + RIDGE)) @ vectors.T
    d = np.sqrt(np.diag(inverse))
    p = -inverse / np.outer(d, d)
    np.fill_diagonal(p, 0.0)
    return np.abs(p)


def best_cut(w):
    n, degree = len(w), w.sum(1)
    laplacian = np.eye(n) - w / np.sqrt(np.outer(degree, degree))
    order = np.argsort(np.linalg.eigh(laplacian)[1][:, 1] / np.sqrt(degree), kind="stable")
    best, side = np.inf, np.ones(n, bool)
    for k in range(n - 1):
        side[order[k]] = False
        if SIDE <= k + 1 <= n - SIDE:
            cut = w[~side][:, side].sum()
            best = min(best, cut / degree[~side].sum() + cut / degree[side].sum())
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--bodies", type=int, default=100)
    parser.add_argument("--samples", type=int, default=6000)
    parser.add_argument("--seed", type=int, default=1000)
    args = parser.parse_args()
    kinds = [("one part, 8 sensors", [8]), ("one part, 12 sensors", [12]),
             ("two parts, 6 + 4", [6, 4]), ("two parts, 8 + 8", [8, 8]),
             ("three parts, 4 + 4 + 4", [4, 4, 4])]
    print("| body | bodies | best cut, range | below %.2f | links' share, range | below %.2f |" %
          (CUT_NEEDED, LINK_SHARE))
    print("|---|---|---|---|---|---|")
    for name, sizes in kinds:
        cuts, shares = [], []
        for b in range(args.bodies):
            rng = np.random.default_rng([args.seed, b, len(sizes), sum(sizes)])
            w = partial_correlations(body(rng, sizes, args.samples))
            n = len(w)
            shares.append(np.mean(w.sum(1) ** 2 / (w ** 2).sum(1)) / (n - 1))
            cuts.append(best_cut(w))
        cuts, shares = np.array(cuts), np.array(shares)
        print("| %s | %d | %.3f-%.3f | %d | %.2f-%.2f | %d |" % (
            name, args.bodies, cuts.min(), cuts.max(), (cuts < CUT_NEEDED).sum(), shares.min(),
            shares.max(), (shares < LINK_SHARE).sum()))


if __name__ == "__main__":
    main()
