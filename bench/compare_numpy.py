#!/usr/bin/python3
"""One lag search, bodyschema against numpy, in one run on one machine.

For each size, runs `bodyschema bench` with each backend (1 thread and all
cores) and times the numpy yardstick's SEM variants (GEMM and FFT, float32
and float64) on random data of the same size, then prints a Markdown table of
times and of the ratio fastest-numpy / bodyschema (above 1: bodyschema is
faster). docs/findings.md quotes its output.

Usage: bench/compare_numpy.py BODYSCHEMA REF_PIPELINE.py [--sizes n,w,T ...]
REF_PIPELINE.py is the numpy reference pipeline (numpy and scipy, from
Debian: python3-numpy python3-scipy). Needs a quiet machine for fair numbers.
"""
import argparse
import importlib.util
import os
import subprocess
import time

import numpy as np


def best_of(fn, budget=2.0, at_least=3):
    best, spent, reps = float("inf"), 0.0, 0
    while reps < at_least or spent < budget:
        start = time.perf_counter()
        fn()
        took = time.perf_counter() - start
        best, spent, reps = min(best, took), spent + took, reps + 1
        if took > budget:
            break
    return best


def bench_line(binary, n, w, t, backend, threads):
    out = subprocess.run([binary, "bench", "--sensors", str(n), "--window", str(w), "--max-lag",
                          str(t), "--backend", backend, "--threads", str(threads), "--seconds", "2"],
                         check=True, capture_output=True, text=True).stdout.strip().splitlines()[-1]
    fields = out.split()
    return float(fields[fields.index("lag_search_best") + 1])


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("binary")
    parser.add_argument("reference")
    parser.add_argument("--sizes", nargs="*", default=["8,60,90", "8,80,200", "64,80,200",
                                                       "256,80,200", "1024,80,200"])
    args = parser.parse_args()
    spec = importlib.util.spec_from_file_location("ref_pipeline", args.reference)
    ref = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ref)
    cores = os.cpu_count()
    variants = [("gemm f32", lambda X, w, t: ref.sem_gemm(X, w, t, dtype=np.float32)),
                ("gemm f64", lambda X, w, t: ref.sem_gemm(X, w, t, dtype=np.float64)),
                ("fft f32", lambda X, w, t: ref.sem_fft(X, w, t, dtype=np.float32)),
                ("fft f64", lambda X, w, t: ref.sem_fft(X, w, t, dtype=np.float64))]
    print(f"| n, w, T | direct 1 thread | direct {cores} | float32 1 thread | float32 {cores} "
          "| fastest numpy | numpy / float32 (all cores) |")
    print("|---|---|---|---|---|---|---|")
    for size in args.sizes:
        n, w, t = (int(v) for v in size.split(","))
        ours = {(b, k): bench_line(args.binary, n, w, t, b, k)
                for b in ("direct", "float32") for k in (1, cores)}
        X = np.random.default_rng(n).standard_normal((n, w + 2 * t))
        numpy_times = {label: best_of(lambda: fn(X, w, t)) for label, fn in variants}
        label, fastest = min(numpy_times.items(), key=lambda item: item[1])
        print(f"| {n}, {w}, {t} | {ours[('direct', 1)]:.4g} s | {ours[('direct', cores)]:.4g} s "
              f"| {ours[('float32', 1)]:.4g} s | {ours[('float32', cores)]:.4g} s "
              f"| {fastest:.4g} s ({label}) | {fastest / ours[('float32', cores)]:.2f} |",
              flush=True)


if __name__ == "__main__":
    main()
