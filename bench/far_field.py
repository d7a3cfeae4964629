#!/usr/bin/python3
"""The far-field fit on random arrays of every geometry, against its noise floor.

Each array: N sensors uniform in a ball of 0.15 m (a disc in 2D), M plane waves
at 343 m/s from the whole sphere, the upper hemisphere, a band within 20
degrees of the horizon, or the plane (2D); timing noise SIGMA; a share of the
cells missing and a share wild (uniform in +-WILD_SCALE s). Each array is fitted
by the Python module (`estimate_arrivals(model="far-field")`, the command's
fit) and scored by its Procrustes error against the truth.

The noise floor is the Cramer-Rao bound of the model with directions and event
times unknown (docs/method.md, "The noise floor"), over the clean present cells,
in the same units (RMS position error / RMS radius of the truth).

Usage: bench/far_field.py --python build/python [--arrays 10] [--missing 0.15]
                          [--wild 0.01] [--wild-scale 5e-3] [--events 400]
                          [--kinds sphere,hemisphere,band,plane]
Prints, per geometry: arrays refused, arrays beyond 1.25 x floor + 0.005, and the
mean error against the mean floor.
"""
import argparse
import sys

import numpy as np


def directions(kind, m, rng):
    if kind == "plane":
        a = rng.uniform(0, 2 * np.pi, m)
        return np.c_[np.cos(a), np.sin(a)]
    if kind == "band":
        az = rng.uniform(0, 2 * np.pi, m)
        el = np.radians(rng.uniform(-20, 20, m))
        return np.c_[np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)]
    u = rng.normal(size=(m, 3))
    u /= np.linalg.norm(u, axis=1)[:, None]
    if kind == "hemisphere":
        u[:, 2] = np.abs(u[:, 2])
    return u


def noise_floor(p, u, clean, sigma, c):
    """RMS position error of an efficient estimator / RMS radius: the Fisher
    information of the positions with each event's time and direction (its
    tangent steps) eliminated, pseudo-inverted past the gauge."""
    n, d = p.shape
    q = p / c
    information = np.zeros((n * d, n * d))
    for k in range(u.shape[0]):
        seen = np.nonzero(clean[:, k])[0]
        if len(seen) == 0:
            continue
        tangent = np.eye(d) - np.outer(u[k], u[k])
        event = np.c_[np.ones(len(seen)), q[seen] @ tangent]
        sensors = np.zeros((len(seen), n * d))
        for row, i in enumerate(seen):
            sensors[row, i * d:(i + 1) * d] = u[k]
        coupling = sensors.T @ event
        information += sensors.T @ sensors - coupling @ np.linalg.pinv(event.T @ event) @ coupling.T
    values = np.linalg.eigvalsh(information)
    gauge = d * (d + 1) // 2
    trace = np.sum(1.0 / values[gauge:])
    centred = p - p.mean(0)
    return c * sigma * np.sqrt(trace / n) / np.sqrt((centred ** 2).sum(1).mean())


def procrustes(truth, estimate):
    a = truth - truth.mean(0)
    a /= np.sqrt((a ** 2).sum(1).mean())
    b = estimate - estimate.mean(0)
    u, s, vt = np.linalg.svd(b.T @ a)
    scale = s.sum() / (b ** 2).sum()
    return np.sqrt(((scale * b @ (u @ vt) - a) ** 2).sum(1).mean())


def array(kind, seed, args):
    rng = np.random.default_rng(seed)
    d = 2 if kind == "plane" else 3
    n = 12 if kind == "plane" else 16
    p = rng.normal(size=(n, d))
    p /= np.linalg.norm(p, axis=1)[:, None]
    p *= 0.15 * rng.uniform(0, 1, n)[:, None] ** (1 / d)
    u = directions(kind, args.events, rng)
    o = rng.uniform(0, 10, args.events)
    t = o[None, :] + p @ u.T / 343.0 + args.sigma * rng.normal(size=(n, args.events))
    wild = rng.uniform(size=t.shape) < args.wild
    t[wild] += rng.uniform(-args.wild_scale, args.wild_scale, wild.sum())
    t[rng.uniform(size=t.shape) < args.missing] = np.nan
    clean = ~np.isnan(t) & ~wild
    return p, t, noise_floor(p, u, clean, args.sigma, 343.0), d


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--python", required=True, help="the folder of the bodyschema module")
    parser.add_argument("--arrays", type=int, default=10)
    parser.add_argument("--events", type=int, default=400)
    parser.add_argument("--sigma", type=float, default=20e-6)
    parser.add_argument("--missing", type=float, default=0.15)
    parser.add_argument("--wild", type=float, default=0.01)
    parser.add_argument("--wild-scale", type=float, default=5e-3)
    parser.add_argument("--kinds", default="sphere,hemisphere,band,plane")
    args = parser.parse_args()
    sys.path.insert(0, args.python)
    import bodyschema
    print("| geometry | refused | beyond 1.25 x floor + 0.005 | mean error | mean floor |")
    print("|---|---|---|---|---|")
    for kind in args.kinds.split(","):
        errors, floors, refused, beyond = [], [], 0, 0
        for seed in range(args.arrays):
            p, t, floor, d = array(kind, 1000 + seed, args)
            try:
                fit = bodyschema.estimate_arrivals(t.T, model="far-field", dim=d, speed=343.0)
            except ValueError:
                refused += 1
                continue
            error = procrustes(p, np.asarray(fit["positions"]))
            errors.append(error)
            floors.append(floor)
            beyond += error > 1.25 * floor + 0.005
        mean = "%.4f" % np.mean(errors) if errors else "-"
        mean_floor = "%.4f" % np.mean(floors) if floors else "-"
        print("| %s | %d of %d | %d | %s | %s |" % (kind, refused, args.arrays, beyond, mean, mean_floor))


if __name__ == "__main__":
    main()
