#!/usr/bin/python3
"""A synthetic binary skin of any size, fast (no simulator).

A SIDE x SIDE sheet of taxels one pitch apart (pitch 1, truth in pitches),
stroked by --fingers fingers: each a disk of radius 1.5 pitches sliding at
0.3 pitches a sample along a straight stroke of 20-60 samples from a random
point in a random direction, lifted for 5 samples between strokes. A taxel
reads 1 while a finger covers it, else 0. Writes RECORDING.csv (t at 50 Hz,
then taxels t0, t1, ..., row-major) and TRUTH.csv (sensor, x, y, z). What
`simulate skin-stroke-binary` records, without MuJoCo, for the sizes where
MuJoCo would take hours; docs/results.md, "Candidate pairs in the
estimator", quotes estimates of it.

Usage: bench/synthetic_skin.py RECORDING.csv TRUTH.csv [--side 64] [--fingers 3]
                               [--rows 3000] [--seed S]
"""
import argparse

import numpy as np


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("recording")
    parser.add_argument("truth")
    parser.add_argument("--side", type=int, default=64)
    parser.add_argument("--fingers", type=int, default=3)
    parser.add_argument("--rows", type=int, default=3000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    side = args.side
    grid = np.stack(np.meshgrid(np.arange(side), np.arange(side)), axis=-1).reshape(-1, 2)
    n = side * side
    fingers = [{"left": 0} for _ in range(args.fingers)]
    names = ["t%d" % i for i in range(n)]
    with open(args.truth, "w") as truth:
        truth.write("sensor,x,y,z\n")
        for name, (x, y) in zip(names, grid):
            truth.write("%s,%d,%d,0\n" % (name, x, y))
    with open(args.recording, "w") as out:
        out.write("t," + ",".join(names) + "\n")
        for t in range(args.rows):
            touched = np.zeros(n, dtype=bool)
            for f in fingers:
                if f["left"] <= 0:
                    f["at"] = rng.uniform(0, side - 1, 2)
                    angle = rng.uniform(0, 2 * np.pi)
                    f["step"] = 0.3 * np.array([np.cos(angle), np.sin(angle)])
                    f["left"] = int(rng.integers(20, 61))
                f["left"] -= 1
                f["at"] = f["at"] + f["step"]
                if f["left"] > 5:
                    touched |= np.hypot(*(grid - f["at"]).T) < 1.5
            out.write("%.2f," % (t * 0.02) + ",".join("1" if v else "0" for v in touched) + "\n")


if __name__ == "__main__":
    main()
