#!/usr/bin/python3
"""One lag search, bodyschema against numpy, in one run on one machine.

For each size, runs `bodyschema bench` with each backend and auto (1 thread
and all cores) and times the numpy yardstick's SEM variants (GEMM and FFT, float32
and float64) on random data of the same size, then prints a Markdown table of
times and of the ratio fastest-numpy / bodyschema's auto on all cores (above 1:
bodyschema is faster). docs/results.md quotes its output.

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
    backends = ("direct", "float32", "fft", "auto")
    header = " | ".join(f"{b} 1 thread | {b} {cores}" for b in backends)
    print(f"| n, w, T | {header} | fastest numpy | numpy / auto ({cores} threads) |")
    print("|---" * (2 + 2 * len(backends)) + "|---|")
    for size in args.sizes:
        n, w, t = (int(v) for v in size.split(","))
        ours = {(b, k): bench_line(args.binary, n, w, t, b, k)
                for b in backends for k in (1, cores)}
        X = np.random.default_rng(n).standard_normal((n, w + 2 * t))
        numpy_times = {label: best_of(lambda: fn(X, w, t)) for label, fn in variants}
        label, fastest = min(numpy_times.items(), key=lambda item: item[1])
        cells = " | ".join(f"{ours[(b, k)]:.4g} s" for b in backends for k in (1, cores))
        print(f"| {n}, {w}, {t} | {cells} | {fastest:.4g} s ({label}) "
              f"| {fastest / ours[('auto', cores)]:.2f} |", flush=True)


if __name__ == "__main__":
    main()
