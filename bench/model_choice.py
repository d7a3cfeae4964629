#!/usr/bin/python3
"""`--model auto` on random tables of every kind, beside each path run alone.

Kinds (sensors x events, times in s):
  sphere, band, plane  plane waves (bench/far_field.py's arrays: 16 sensors in a
                       0.15 m ball or 12 on a disc, 400 events, 343 m/s, 20 us);
  skin, room           point sources (bench/point_source.py's tables);
  strokes              plane waves across a 0.2 m skin whose speed changes from
                       event to event (x0.5 to x2 of 20 m/s): no fixed speed;
  diffusion            touches on the skin that spread as t = (d / 0.1 m)^2 x 10 ms;
  random               times that say nothing of the layout.
Each table gets --noise x the kind's timing noise, and --missing and --wild
cells as the two benches make them. Every table is fitted by `model="auto"`
and by each path alone (pairwise, far-field, point-source), all scored by the
Procrustes error against the truth (after the best scale: the pairwise path
has none). A refused fit scores 1.

Usage: bench/model_choice.py --python build/python [--kinds K,K] [--seeds 5]
           [--noise 1] [--missing 0.15] [--wild 0.01]
Prints, per kind: how often auto chose each path, auto's mean error, each
path's, and the best of the three per table (the oracle).
"""
import argparse
import importlib.util
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
PATHS = ["pairwise", "far-field", "point-source"]


def load(name):
    spec = importlib.util.spec_from_file_location(name, os.path.join(HERE, name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def spoil(t, rng, missing, wild, wild_scale):
    wild_cells = rng.uniform(size=t.shape) < wild
    t[wild_cells] += rng.uniform(-wild_scale, wild_scale, wild_cells.sum())
    t[rng.uniform(size=t.shape) < missing] = np.nan
    return t


def table(kind, seed, args, far_field, point_source):
    """(truth n x d, times n x m, dim, speed)."""
    class Options:
        pass
    options = Options()
    options.missing, options.wild = args.missing, args.wild
    if kind in ("sphere", "band", "plane"):
        options.events, options.sigma, options.wild_scale = 400, 2e-5 * args.noise, 5e-3
        p, t, _, d = far_field.array(kind, seed, options)
        return p, t, d, 343.0
    if kind in ("skin", "room"):
        options.sigma = (2e-4 if kind == "skin" else 2e-5) * args.noise
        p, _, c, _, t, _, d = point_source.table(kind, np.random.default_rng(seed), options)
        return p, t, d, c
    rng = np.random.default_rng(seed)
    n, m = 30, 600
    p = rng.uniform(0, 0.2, (n, 2))
    t = rng.uniform(0, 10, m)[None, :]
    if kind == "strokes":
        angle = rng.uniform(0, 2 * np.pi, m)
        speed = 20.0 * rng.uniform(0.5, 2.0, m)
        t = t + (p @ np.c_[np.cos(angle), np.sin(angle)].T) / speed[None, :]
    elif kind == "diffusion":
        x = rng.uniform(0, 0.2, (m, 2))
        t = t + 0.01 * (np.linalg.norm(p[:, None] - x[None], axis=2) / 0.1) ** 2
    else:
        t = t + rng.uniform(0, 0.01, (n, m))
    t = t + rng.normal(0, 2e-4 * args.noise, (n, m))
    return p, spoil(t, rng, args.missing, args.wild, 0.05), 2, 20.0


def fit(bodyschema, procrustes, p, t, d, c, model):
    try:
        speed = None if model == "pairwise" else c
        result = bodyschema.estimate_arrivals(t.T.copy(), model=model, dim=d, speed=speed)
    except ValueError:
        return 1.0, "refused"
    return procrustes(p, result["positions"]), result["model"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--python", required=True, help="folder of the bodyschema module")
    parser.add_argument("--kinds",
                        default="sphere,band,plane,skin,room,strokes,diffusion,random")
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--noise", type=float, default=1.0, help="x each kind's timing noise")
    parser.add_argument("--missing", type=float, default=0.15)
    parser.add_argument("--wild", type=float, default=0.01)
    args = parser.parse_args()
    sys.path.insert(0, args.python)
    import bodyschema

    far_field, point_source = load("far_field"), load("point_source")
    procrustes = point_source.procrustes
    print(f"noise x{args.noise:g}, missing {args.missing:.0%}, wild {args.wild:.0%}, "
          f"{args.seeds} seeds per kind; mean Procrustes error (a refusal scores 1)")
    print("| kind | auto chose (pairwise / far-field / point-source) | auto | pairwise | "
          "far-field | point-source | best per table |")
    print("|---|---|---|---|---|---|---|")
    for kind in args.kinds.split(","):
        chose = {path: 0 for path in PATHS}
        errors = {path: [] for path in PATHS + ["auto", "best"]}
        for seed in range(args.seeds):
            p, t, d, c = table(kind, seed, args, far_field, point_source)
            error, model = fit(bodyschema, procrustes, p, t, d, c, "auto")
            chose[model] += 1
            errors["auto"].append(error)
            alone = [fit(bodyschema, procrustes, p, t, d, c, path)[0] for path in PATHS]
            for path, value in zip(PATHS, alone):
                errors[path].append(value)
            errors["best"].append(min(alone))
        mean = {key: np.mean(values) for key, values in errors.items()}
        print(f"| {kind} | {chose['pairwise']} / {chose['far-field']} / {chose['point-source']} | "
              f"{mean['auto']:.3f} | {mean['pairwise']:.3f} | {mean['far-field']:.3f} | "
              f"{mean['point-source']:.3f} | {mean['best']:.3f} |", flush=True)


if __name__ == "__main__":
    main()
