#!/usr/bin/python3
"""Streams one recording through `bodyschema estimate -`, one binary after the other.

For each binary: the recording's bytes are written to the estimate's standard input as
fast as it reads them (as `cat REC | bodyschema estimate -` would), and the table says its
wall time, the rows it took a second, how many times as fast as the rows come (at the
recording's own rate, from its time column's median step, or --rate), its peak memory
(the process's maximum resident set) and the Procrustes error the summary prints (with
--truth); the last columns are each binary's time and memory over the first's, and whether
its positions are the first's byte for byte.

Usage: bench/stream.py REC.csv BODYSCHEMA [BODYSCHEMA ...] [--truth T.csv] [--rate HZ]
                       [--estimate-args "--method similarity"] [--work DIR]
(the positions written go to --work, by default a temporary folder removed after)
"""
import argparse
import filecmp
import os
import re
import shlex
import statistics
import subprocess
import sys
import tempfile
import threading
import time


def sample_rate(path, rate):
    if rate:
        return rate, sum(1 for _ in open(path, "rb")) - 1
    times, rows = [], 0
    with open(path, "rb") as f:
        f.readline()
        for line in f:
            rows += 1
            if rows <= 1000:
                try:
                    times.append(float(line.split(b",", 1)[0]))
                except ValueError:
                    sys.exit(f"{path}:{rows + 1}: the first column is not a time; give --rate")
    steps = [b - a for a, b in zip(times, times[1:]) if b > a]
    if not steps:
        sys.exit(f"{path}: no time column to take the rate from; give --rate")
    return 1.0 / statistics.median(steps), rows


def feed(path, pipe):
    try:
        with open(path, "rb") as f:
            while chunk := f.read(1 << 20):
                pipe.write(chunk)
    except BrokenPipeError:
        pass  # the estimate stopped early: its exit status says why
    finally:
        try:
            pipe.close()
        except BrokenPipeError:
            pass


def run(binary, recording, truth, extra, output):
    command = [binary, "estimate", "-", "-o", output] + (["--truth", truth] if truth else [])
    command += extra
    start = time.monotonic()
    process = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT)
    feeder = threading.Thread(target=feed, args=(recording, process.stdin))
    feeder.start()
    text = process.stdout.read().decode(errors="replace")
    _, status, usage = os.wait4(process.pid, 0)
    seconds = time.monotonic() - start
    feeder.join()
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"{' '.join(map(shlex.quote, command))} failed:\n{text}")
    found = re.search(r"^procrustes error: (\S+)", text, re.M)
    return seconds, usage.ru_maxrss * 1024, float(found.group(1)) if found else None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("recording")
    parser.add_argument("binaries", nargs="+")
    parser.add_argument("--truth")
    parser.add_argument("--rate", type=float, help="rows a second (default: the time column's)")
    parser.add_argument("--estimate-args", default="", help="more options for estimate")
    parser.add_argument("--work", help="folder for the positions written (default: temporary)")
    args = parser.parse_args()
    if args.rate is not None and not args.rate > 0:
        parser.error(f"--rate {args.rate}: must be above 0")
    rate, rows = sample_rate(args.recording, args.rate)
    if args.work is None:
        with tempfile.TemporaryDirectory() as work:
            table(args, rate, rows, work)
    else:
        os.makedirs(args.work, exist_ok=True)
        table(args, rate, rows, args.work)


def table(args, rate, rows, work):
    print(f"{args.recording}: {rows} rows at {rate:.4g} Hz ({rows / rate:.1f} s of recording)")
    print("| binary | time (s) | rows a second | times as fast as the rows | peak memory (MB) "
          "| Procrustes | time, memory over the first's | positions the first's |")
    print("|---|---|---|---|---|---|---|---|")
    first = None
    for k, binary in enumerate(args.binaries):
        output = os.path.join(work, f"stream-positions-{k}.csv")
        seconds, peak, procrustes = run(binary, args.recording, args.truth,
                                        shlex.split(args.estimate_args), output)
        first = first or (seconds, peak, output)
        same = filecmp.cmp(output, first[2], shallow=False)
        shown = "-" if procrustes is None else f"{procrustes:.4f}"
        print(f"| {binary} | {seconds:.1f} | {rows / seconds:.1f} | {rows / seconds / rate:.2f} "
              f"| {peak / 1e6:.0f} | {shown} | {seconds / first[0]:.3f}, {peak / first[1]:.3f} "
              f"| {'yes' if same else 'no'} |", flush=True)


if __name__ == "__main__":
    main()
