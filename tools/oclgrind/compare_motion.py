"""Compares two BEAT2 .npz motions written by `sigcl generate` (e.g. PoCL vs Oclgrind).

Usage: compare_motion.py A.npz B.npz [--tol T]. Every float array present in both must be
finite in both and agree within T (absolute, default 1e-3: two fp32 devices over a 2-step
tiny-model run). Prints one line per array; exit 1 on any mismatch.
"""
import argparse
import sys

import numpy as np


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--tol", type=float, default=1e-3)
    args = ap.parse_args()
    a, b = np.load(args.a), np.load(args.b)
    bad = 0
    names = [n for n in a.files if n in b.files and a[n].dtype.kind == "f"]
    if not names:
        print(f"compare_motion: no float arrays in common between {args.a} and {args.b}")
        return 1
    for name in names:
        x, y = a[name].astype(np.float64), b[name].astype(np.float64)
        if x.shape != y.shape:
            print(f"{name}: shapes differ {x.shape} vs {y.shape}")
            bad += 1
            continue
        finite = bool(np.isfinite(x).all() and np.isfinite(y).all())
        diff = float(np.abs(x - y).max()) if x.size else 0.0
        ok = finite and diff <= args.tol
        bad += not ok
        print(f"{name}: shape {x.shape} max|d| {diff:.3g} finite {finite} "
              f"{'ok' if ok else 'MISMATCH'}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
