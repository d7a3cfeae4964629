#!/usr/bin/python3
"""Synthetic tactile-skin recordings: a finger sliding over a patch of taxels.

A rows x cols grid of taxels (pitch 1 cm, jittered by 1 mm); a finger (a disk
of radius 1.5 cm) slides in random straight strokes at 5-15 cm/s, lifting
between strokes (0.2-1 s); 30 samples a second (--rate). Binary readings (touched or
not) or pressure (1 - (d / radius)^2 inside the disk), plus noise on pressure.
Writes RECORDING.csv (t, taxel columns) and TRUTH.csv (sensor,x,y,z in m).
With --estimate BODYSCHEMA, it then runs `bodyschema estimate --truth` with
each method for seeds 1..N and prints their mean Procrustes errors.

With --peer SCRIPT --python build/python, the signal-similarity peer (mds and
isomap) runs beside them, scored by the module.

Usage: bench/touch.py OUT_PREFIX [--rows 12] [--cols 12] [--samples 10000]
                      [--rate 30] [--binary] [--seed S] [--estimate BODYSCHEMA --seeds N]
                      [--methods similarity,fused] [--estimate-args "--smoothing 15"]
                      [--peer similarity_map.py --python build/python]
"""
import argparse
import math
import random
import re
import statistics
import subprocess
import sys


def generate(prefix, rows, cols, samples, binary, seed, rate=30.0):
    rng = random.Random(seed)
    pitch, radius = 0.01, 0.015
    taxels = [((c + rng.uniform(-0.1, 0.1)) * pitch, (r + rng.uniform(-0.1, 0.1)) * pitch)
              for r in range(rows) for c in range(cols)]
    width, height = (cols - 1) * pitch, (rows - 1) * pitch
    names = ["taxel%d" % k for k in range(len(taxels))]
    with open(prefix + ".truth.csv", "w") as f:
        f.write("sensor,x,y,z\n")
        for name, (x, y) in zip(names, taxels):
            f.write("%s,%.6g,%.6g,0\n" % (name, x, y))
    t, lifted, stroke = 0, 0, None
    with open(prefix + ".csv", "w") as f:
        f.write("t," + ",".join(names) + "\n")
        for k in range(samples):
            if stroke is None and lifted <= 0:
                start = (rng.uniform(0, width), rng.uniform(0, height))
                angle = rng.uniform(0, 2 * math.pi)
                speed = rng.uniform(0.05, 0.15) / rate
                length = rng.uniform(0.3, 1.0) * max(width, height)
                stroke = [start, (math.cos(angle) * speed, math.sin(angle) * speed),
                          int(length / speed)]
            values = []
            if stroke is not None:
                (x, y), (dx, dy), left = stroke
                for tx, ty in taxels:
                    d2 = ((tx - x) ** 2 + (ty - y) ** 2) / radius ** 2
                    if binary:
                        values.append("1" if d2 < 1 else "0")
                    else:
                        p = max(0.0, 1 - d2) + (rng.gauss(0, 0.02) if d2 < 1 else 0.0)
                        values.append("%.4g" % p)
                stroke = [(x + dx, y + dy), (dx, dy), left - 1]
                if left <= 1:
                    stroke, lifted = None, int(rng.uniform(0.2, 1.0) * rate)
            else:
                lifted -= 1
                values = ["0"] * len(taxels)
            f.write("%.4f," % (k / rate) + ",".join(values) + "\n")
    return len(taxels)


def peer_error(args, prefix, how):
    sys.path.insert(0, args.python)
    import numpy as np
    import bodyschema
    out = prefix + ".peer-%s.csv" % how
    subprocess.run(["/usr/bin/python3", args.peer, prefix + ".csv", out, how], check=True,
                   capture_output=True)
    estimate = np.loadtxt(out, delimiter=",", skiprows=1, usecols=(1, 2))
    truth = np.loadtxt(prefix + ".truth.csv", delimiter=",", skiprows=1, usecols=(1, 2))
    return bodyschema.procrustes_error(truth, estimate)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("prefix")
    parser.add_argument("--rows", type=int, default=12)
    parser.add_argument("--cols", type=int, default=12)
    parser.add_argument("--samples", type=int, default=10000)
    parser.add_argument("--rate", type=float, default=30.0, help="samples a second")
    parser.add_argument("--binary", action="store_true")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--estimate")
    parser.add_argument("--seeds", type=int, default=1)
    parser.add_argument("--peer")
    parser.add_argument("--python")
    parser.add_argument("--methods", default="paper,robust,similarity,fused")
    parser.add_argument("--estimate-args", default="", help="more arguments of every estimate")
    args = parser.parse_args()
    if not args.estimate:
        generate(args.prefix, args.rows, args.cols, args.samples, args.binary, args.seed,
                 args.rate)
        return
    errors = {}
    for seed in range(args.seed, args.seed + args.seeds):
        prefix = "%s-%d" % (args.prefix, seed)
        generate(prefix, args.rows, args.cols, args.samples, args.binary, seed, args.rate)
        for method in args.methods.split(","):
            out = subprocess.run([args.estimate, "estimate", prefix + ".csv", "--truth",
                                  prefix + ".truth.csv", "--method", method, "-o", "/dev/null"] +
                                 args.estimate_args.split(),
                                 capture_output=True, text=True)
            match = re.search(r"procrustes error: (\S+)", out.stdout)
            errors.setdefault(method, []).append(float(match.group(1)) if match else float("nan"))
        for how in ("mds", "isomap") if args.peer else ():
            errors.setdefault("peer " + how, []).append(peer_error(args, prefix, how))
    for method, values in errors.items():
        print("%-12s %.3f" % (method, statistics.mean(values)))


if __name__ == "__main__":
    main()
