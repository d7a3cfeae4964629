#!/usr/bin/python3
"""A fault for a binary skin's recording: some taxels flicker.

Copies RECORDING.csv (t, then binary taxel columns) to OUT.csv with a share of
the taxels, drawn by --seed, flickering: each of their readings flipped (0 to
1, 1 to 0) with probability --rate. A flickering taxel fires now and then on
its own, weakly like every other taxel. docs/results.md, "The neighbour
graph", quotes the similarity and fused methods on such recordings.

Usage: bench/flicker.py RECORDING.csv OUT.csv [--share 0.1] [--rate 0.01] [--seed S]
"""
import argparse
import random


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("recording")
    parser.add_argument("out")
    parser.add_argument("--share", type=float, default=0.1, help="share of the taxels that flicker")
    parser.add_argument("--rate", type=float, default=0.01, help="chance a reading is flipped")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    with open(args.recording) as source, open(args.out, "w") as out:
        header = source.readline()
        out.write(header)
        taxels = len(header.strip().split(",")) - 1
        flickering = sorted(rng.sample(range(taxels), int(args.share * taxels)))
        for line in source:
            cells = line.rstrip("\n").split(",")
            for k in flickering:
                if rng.random() < args.rate:
                    cells[k + 1] = "1" if float(cells[k + 1]) == 0.0 else "0"
            out.write(",".join(cells) + "\n")


if __name__ == "__main__":
    main()
