#!/usr/bin/python3
"""Reproduces the coefficients of kernels/erf.cl and its error bound.

  /usr/bin/python3 tools/fit_erf.py [--check kernels/erf.cl]

With --check it also fails (exit 1) unless the file spells exactly these coefficients, in this
order, and the fp32 error is within the bound its header states (ctest erf_coefficients).

Fits, by Chebyshev least squares in float64 on 6000 Chebyshev nodes,
  erf(z)/z as a degree-6 polynomial in w = z² over [0, 1]            (|z| < 1)
  erfc(a) as a degree-12 polynomial in t = a − 2.5 over a ∈ [1, 4]   (|z| ≥ 1)
rounds the coefficients to fp32, prints them highest degree first as the kernel spells them
(hex floats), and evaluates the kernel's formula in fp32 with fused multiply-adds against
math.erf on 400001 points of [0, 4.5]. erf is odd, so the negative half is the same.
"""
import argparse
import re
import sys
from math import erf, erfc

import numpy as np

F32 = np.float32
NODES = 6000
NEAR_DEGREE, FAR_DEGREE = 6, 12
SPLIT, CENTRE, CLAMP = 1.0, 2.5, 4.0
BOUND = 1.24e-7  # kernels/erf.cl's stated absolute error


def chebyshev_nodes(a, b, n):
    k = np.arange(n)
    return (a + b) / 2 + (b - a) / 2 * np.cos(np.pi * (k + 0.5) / n)


def fit(x, f, degree):
    """Monomial coefficients, lowest degree first, rounded to fp32."""
    series = np.polynomial.chebyshev.Chebyshev.fit(x, f, degree)
    return [F32(c) for c in series.convert(kind=np.polynomial.Polynomial).coef]


def horner_fma(coef, x):
    """Horner's rule in fp32 where each step is one rounding (an FMA): the product of two fp32
    values is exact in float64, so rounding the float64 sum once to fp32 is the FMA's result
    (up to a double rounding that is rarer than 1 in 2^29)."""
    p = np.full_like(x, coef[-1])
    for c in reversed(coef[:-1]):
        p = (p.astype(np.float64) * x.astype(np.float64) + np.float64(c)).astype(F32)
    return p


def kernel_literal(c):
    """An fp32 value as the kernel spells it: 0x1.4a9dacp-14f."""
    mantissa, exponent = float(c).hex().split("p")
    return mantissa.rstrip("0").rstrip(".") + "p" + exponent + "f"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", metavar="ERF_CL", help="compare with this kernel file")
    args = ap.parse_args(argv)

    w = chebyshev_nodes(0.0, SPLIT * SPLIT, NODES)
    near = fit(w, np.vectorize(erf)(np.sqrt(w)) / np.sqrt(w), NEAR_DEGREE)
    a = chebyshev_nodes(SPLIT, CLAMP, NODES)
    far = fit(a - CENTRE, np.vectorize(erfc)(a), FAR_DEGREE)

    z = np.linspace(0.0, 4.5, 400001).astype(F32)
    near_value = z * horner_fma(near, z * z)
    t = (np.minimum(z, F32(CLAMP)) - F32(CENTRE)).astype(F32)
    far_value = F32(1) - horner_fma(far, t)
    value = np.where(z < SPLIT, near_value, far_value)
    error = np.abs(value.astype(np.float64) - np.vectorize(erf)(z.astype(np.float64)))

    literals = []
    for name, coef in (("P (near, in w)", near), ("Q (far, in t)", far)):
        spelled = [kernel_literal(c) for c in reversed(coef)]
        literals += spelled
        print(name + ", highest degree first:")
        print("  " + ", ".join(spelled))
    print(f"max |erf error| in fp32: {error.max():.3g} at z = {z[error.argmax()]:.6g}")
    if not args.check:
        return 0
    with open(args.check) as f:
        in_kernel = re.findall(r"-?0x1\.[0-9a-f]*p[-+]\d+f", f.read())
    if in_kernel != literals:
        print(f"{args.check}: its coefficients {in_kernel} are not this fit's {literals}",
              file=sys.stderr)
        return 1
    if error.max() > BOUND * 1.005:  # the bound is quoted to three digits
        print(f"{args.check}: fp32 error {error.max():.3g} exceeds the stated {BOUND:g}",
              file=sys.stderr)
        return 1
    print(f"{args.check}: the same {len(literals)} coefficients, error within {BOUND:g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
