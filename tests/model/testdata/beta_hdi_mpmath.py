#!/usr/bin/env python3
"""Reference highest-density intervals of Beta(a, b) for tests/model/beta_bernoulli_test.cc
(BetaBernoulli.HighestDensityIntervalMatchesMpmath), solved with mpmath at 40 digits and
by bisection only, so that nothing is shared with the C++ method (Newton's method on the
density level): the ends l < mode < u with g(l) = g(u), g the log kernel
(a-1) log x + (b-1) log(1-x), and I_u(a, b) - I_l(a, b) = level.

Run: python3 tests/model/testdata/beta_hdi_mpmath.py  (takes about a minute)
"""
import mpmath as mp

mp.mp.dps = 40


def bisect(f, lo, hi, steps=140):
    f_lo = f(lo)
    for _ in range(steps):
        mid = (lo + hi) / 2
        f_mid = f(mid)
        if (f_mid > 0) == (f_lo > 0):
            lo, f_lo = mid, f_mid
        else:
            hi = mid
    return (lo + hi) / 2


def hdi(a, b, level):
    a, b, level = mp.mpf(a), mp.mpf(b), mp.mpf(level)
    mode = (a - 1) / (a + b - 2)
    g = lambda x: (a - 1) * mp.log(x) + (b - 1) * mp.log(1 - x)
    upper = lambda l: bisect(lambda u: g(u) - g(l), mode, 1 - mp.mpf(10) ** -35)
    mass = lambda l: mp.betainc(a, b, l, upper(l), regularized=True) - level
    lower = bisect(mass, mp.mpf(10) ** -35, mode)
    return lower, upper(lower)


CASES = [(2, 5, 0.9), (3, 7, 0.9), (1.5, 1.5, 0.5), (50, 3, 0.95), (1001, 10, 0.9),
         (2.5, 4000, 0.99), (30.5, 12.5, 0.8), (1.2, 3, 0.9), (4, 1.5, 0.99),
         (1000, 2000, 0.9)]

if __name__ == "__main__":
    for a, b, level in CASES:
        lower, upper = hdi(a, b, level)
        print(f"      {{{a}, {b}, {level}, {mp.nstr(lower, 17)}, {mp.nstr(upper, 17)}}},",
              flush=True)
