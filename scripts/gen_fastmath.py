"""Generates the atan polynomial of crates/marey/src/real/fastmath.rs (its output is committed).

atan(t) = t * g(t^2) on |t| <= tan(pi/8); g is fitted by Chebyshev interpolation at 60 digits
(near-minimax), 12 coefficients, whose fit error (1.3e-18) is far below f64's half ulp.
Run: python scripts/gen_fastmath.py   (needs mpmath, a dev-only tool, not a project dependency)
"""

import mpmath as mp

mp.mp.dps = 60
hi = mp.tan(mp.pi / 8) ** 2


def g(u):
    return mp.atan(mp.sqrt(u)) / mp.sqrt(u) if u != 0 else mp.mpf(1)


poly, err = mp.chebyfit(g, [0, hi], 12, error=True)
print(f"// fit error {mp.nstr(err, 3)}; highest degree first (Horner order)")
print("const ATAN_POLY: [Real; 12] = [")
for c in poly:
    print(f"    {mp.nstr(c, 20, min_fixed=-1, max_fixed=-1)},")
print("];")
