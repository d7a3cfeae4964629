#!/usr/bin/python3
"""The point-source fit on random skins and rooms, against its noise floor and
beside the pairwise statistic (the path such tables took before the model).

skin: 30 taxels uniform on a 0.2 m patch, 600 touches uniform on it, a 20 m/s
      surface wave, onsets to SIGMA (default 0.2 ms);
room: 12 microphones uniform in a ball of 0.25 m, 40 claps uniform in the box
      [-2, 2] x [-2, 2] x [-1, 1.5] m about it, 343 m/s, SIGMA 20 us.
A share of the cells missing and a share wild (uniform in +-WILD_SCALE s). Each
table is fitted by the Python module (`estimate_arrivals(model="point-source")`,
the command's fit) and scored by its rigid RMS error against the truth in
metres; the pairwise statistic (`statistic="upper"`, up to scale) by its
Procrustes error (RMS error after the best scale / RMS radius of the truth).

The noise floor is the Cramer-Rao bound of the model with sources and emission
times unknown (docs/method.md, "Point-source events"), over the clean present
cells, in metres.

Usage: bench/point_source.py --python build/python [--kinds skin,room]
           [--arrays 10] [--missing 0.15] [--wild 0.01] [--sigma S]
Prints, per kind: arrays refused, arrays beyond 1.5 x floor, the mean error
against the mean floor, the mean time per fit, and the pairwise statistic's
mean Procrustes error.
"""
import argparse
import sys
import time

import numpy as np


def rigid_rms(truth, fit):
    a = truth - truth.mean(0)
    b = fit - fit.mean(0)
    u, _, vt = np.linalg.svd(b.T @ a)
    return np.sqrt(((b @ (u @ vt) - a) ** 2).sum() / len(a))


def procrustes(truth, fit):
    a = truth - truth.mean(0)
    b = fit - fit.mean(0)
    u, s, vt = np.linalg.svd(b.T @ a)
    scale = s.sum() / (b ** 2).sum()
    return np.sqrt(((scale * b @ (u @ vt) - a) ** 2).sum() / (a ** 2).sum())


def noise_floor(p, x, c, sigma, clean):
    """c sigma sqrt(tr(I^+) / n), I the sensors' information, events eliminated."""
    n, d = p.shape
    info = np.zeros((n * d, n * d))
    for k in range(len(x)):
        idx = np.where(clean[:, k])[0]
        if len(idx) == 0:
            continue
        g = p[idx] - x[k]
        g /= np.linalg.norm(g, axis=1)[:, None]
        e = np.hstack([np.ones((len(idx), 1)), -g])
        c_inv = np.linalg.pinv(e.T @ e)
        w = np.einsum("ai,aj->aij", g, e)
        v = w @ c_inv
        for a, i in enumerate(idx):
            info[i * d:(i + 1) * d, i * d:(i + 1) * d] += np.outer(g[a], g[a])
            for b, j in enumerate(idx):
                info[i * d:(i + 1) * d, j * d:(j + 1) * d] -= v[a] @ w[b].T
    values = np.linalg.eigvalsh(info)[d * (d + 1) // 2:]
    return c * sigma * np.sqrt((1.0 / values).sum() / n)


def table(kind, rng, args):
    if kind == "skin":
        n, m, d, c, sigma = 30, 600, 2, 20.0, args.sigma or 2e-4
        p = rng.uniform(0, 0.2, (n, d))
        x = rng.uniform(0, 0.2, (m, d))
        wild_scale = 0.05
    else:
        n, m, d, c, sigma = 12, 40, 3, 343.0, args.sigma or 2e-5
        p = rng.normal(size=(n, d))
        p *= (0.25 * rng.uniform(size=n) ** (1 / 3) / np.linalg.norm(p, axis=1))[:, None]
        x = rng.uniform([-2, -2, -1], [2, 2, 1.5], (m, d))
        wild_scale = 5e-3
    o = rng.uniform(0, 10, m)
    t = o[None, :] + np.linalg.norm(p[:, None, :] - x[None, :, :], axis=2) / c
    t += rng.normal(0, sigma, t.shape)
    present = rng.random(t.shape) >= args.missing
    wild = (rng.random(t.shape) < args.wild) & present
    t[wild] += rng.uniform(-wild_scale, wild_scale, wild.sum())
    t[~present] = np.nan
    return p, x, c, sigma, t, present & ~wild, d


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--python", required=True, help="folder of the bodyschema module")
    parser.add_argument("--kinds", default="skin,room")
    parser.add_argument("--arrays", type=int, default=10)
    parser.add_argument("--missing", type=float, default=0.15)
    parser.add_argument("--wild", type=float, default=0.01)
    parser.add_argument("--sigma", type=float, default=None, help="timing noise, s")
    args = parser.parse_args()
    sys.path.insert(0, args.python)
    import bodyschema

    print(f"missing {args.missing:.0%}, wild {args.wild:.0%}, {args.arrays} tables per kind")
    for kind in args.kinds.split(","):
        errors, floors, pairwise, seconds, refused, beyond = [], [], [], [], 0, 0
        for seed in range(args.arrays):
            rng = np.random.default_rng(seed)
            p, x, c, sigma, t, clean, d = table(kind, rng, args)
            start = time.perf_counter()
            try:
                fit = bodyschema.estimate_arrivals(t.T.copy(), model="point-source", dim=d,
                                                   speed=c)
            except ValueError as error:
                print(f"  {kind} {seed}: refused: {error}")
                refused += 1
                continue
            seconds.append(time.perf_counter() - start)
            error, floor = rigid_rms(p, fit["positions"]), noise_floor(p, x, c, sigma, clean)
            errors.append(error)
            floors.append(floor)
            beyond += error > 1.5 * floor
            upper = bodyschema.estimate_arrivals(t.T.copy(), dim=d, statistic="upper")
            pairwise.append(procrustes(p, upper["positions"]))
        print(f"{kind}: refused {refused}, beyond 1.5 x floor {beyond}; error {np.mean(errors):.3g} m"
              f" (floor {np.mean(floors):.3g} m, ratio {np.mean(errors) / np.mean(floors):.2f});"
              f" {np.mean(seconds):.2f} s per fit; pairwise statistic's Procrustes"
              f" {np.mean(pairwise):.3f}")


if __name__ == "__main__":
    main()
