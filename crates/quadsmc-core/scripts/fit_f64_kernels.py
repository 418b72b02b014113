"""Coefficients of the f64 kernels in `src/math.rs` (`f64_native`).

Each kernel is a polynomial in z = r² fitted by Chebyshev interpolation at
60 significant digits (mpmath's `chebyfit`, close to minimax) and rounded
to the nearest double:

* S(z) = (sin r − r) / (r·z)          on z ∈ [0, (π/4)²],  sin r = r + r·z·S(z)
* C(z) = (cos r − 1 + z/2) / z²       on z ∈ [0, (π/4)²],  cos r = 1 − z/2 + z²·C(z)
* A(z) = (atan t − t) / (t·z)         on z ∈ [0, (7/16)²], atan t = t + t·z·A(z)

and the constants split for exact argument reduction: π/2 as three parts
(33 + 33 + 53 significant bits, so k·part is exact for |k| < 2²⁰), and
atan(1/2), atan(1) = π/4, atan(3/2), π/2 and π each as a double plus the
rounding remainder.

Run with mpmath installed (`pip install mpmath`); prints Rust constants
and, to stderr, each fit's error after rounding (relative to the kernel's
share of the result). `tests/python/test_kernels.py` checks that the
constants in `math.rs` are what this prints.
"""

import sys

import mpmath as mp

mp.mp.dps = 60

KERNELS = [
    # name, function of z, upper end of z, number of coefficients
    ("SIN", lambda z: (mp.sin(mp.sqrt(z)) - mp.sqrt(z)) / (mp.sqrt(z) * z), (mp.pi / 4) ** 2, 7),
    ("COS", lambda z: (mp.cos(mp.sqrt(z)) - 1 + z / 2) / (z * z), (mp.pi / 4) ** 2, 6),
    ("ATAN", lambda z: (mp.atan(mp.sqrt(z)) - mp.sqrt(z)) / (mp.sqrt(z) * z), (mp.mpf(7) / 16) ** 2, 12),
]


def fit(g, top, n):
    """Coefficients, lowest degree first, rounded to doubles."""
    poly = mp.chebyfit(g, [mp.mpf(0), top], n)
    return [float(c) for c in reversed(poly)]


def rounded_error(coeffs, g, top):
    """Largest |P(z) − g(z)|·z over a dense grid (the error it adds to the
    result, relative to r or t)."""
    def p(z):
        acc = mp.mpf(0)
        for c in reversed(coeffs):
            acc = acc * z + mp.mpf(c)
        return acc
    grid = mp.linspace(top / 4000, top, 4000)
    return max(abs(p(z) - g(z)) * z for z in grid)


def split(value, bits):
    """`value` rounded toward zero to `bits` significant bits."""
    m, e = mp.frexp(value)
    return float(mp.ldexp(mp.floor(mp.ldexp(m, bits)), e - bits))


def rust_array(name, coeffs, doc):
    body = "".join(f"    {c!r},\n" for c in coeffs)
    return f"/// {doc}\nconst {name}: [f64; {len(coeffs)}] = [\n{body}];\n"


def main():
    docs = {
        "SIN": "S(z), lowest degree first: sin r = r + r·z·S(z) on |r| ≤ π/4.",
        "COS": "C(z), lowest degree first: cos r = 1 − z/2 + z²·C(z) on |r| ≤ π/4.",
        "ATAN": "A(z), lowest degree first: atan t = t + t·z·A(z) on |t| ≤ 7/16.",
    }
    out = []
    for name, g, top, n in KERNELS:
        coeffs = fit(g, top, n)
        print(f"{name}: {n} coefficients, error {mp.nstr(rounded_error(coeffs, g, top), 3)}",
              file=sys.stderr)
        out.append(rust_array(name, coeffs, docs[name]))
    half_pi = mp.pi / 2
    p1 = split(half_pi, 33)
    p2 = split(half_pi - p1, 33)
    p3 = float(half_pi - p1 - p2)
    out.append(f"/// π/2 = PIO2_1 + PIO2_2 + PIO2_3 (33, 33 and 53 significant bits).\n"
               f"const PIO2_1: f64 = {p1!r};\nconst PIO2_2: f64 = {p2!r};\nconst PIO2_3: f64 = {p3!r};\n")
    split_constants = [
        ("ATAN_HALF", "atan(1/2)", mp.atan(mp.mpf(1) / 2)),
        ("PIO4", "π/4", mp.pi / 4),
        ("ATAN_THREE_HALVES", "atan(3/2)", mp.atan(mp.mpf(3) / 2)),
        ("PIO2", "π/2", half_pi),
        ("PI", "π", mp.pi),
    ]
    for name, label, v in split_constants:
        hi = float(v)
        lo = float(v - hi)
        out.append(f"/// {label} = {name}_HI + {name}_LO.\n"
                   f"const {name}_HI: f64 = {hi!r};\nconst {name}_LO: f64 = {lo!r};\n")
    print("\n".join(out), end="")


if __name__ == "__main__":
    main()
