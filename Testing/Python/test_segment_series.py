#!/usr/bin/env python3
"""The constants and measured bounds of the segment integral, rederived at 40+ digits.

Rendering/zooSegmentIntegral.h stores exact series to 21 digits and chooses series orders and
branches from bounds that Documents/segment-integral.md says were measured at 40 digits. This test
remeasures them from first principles with Python's exact rationals (fractions) and 60-digit
decimals, with nothing but the standard library, reading the tables from the header itself:

- kFrontSeries: Front = 1 - Psi = sum_n (-1)^(n+1)/n! int_0^1 E(x)^n dx, E = a x + (c - a) x^2/2,
  expanded exactly into the coefficients of a^k c^m; each stored value within 1e-20 of the exact
  one (relative), the constant term exactly 0.
- kDawsonSeries = 1/(n! (2n + 1)) and kRybickiWeights = exp(-(n/4)^2), n = 1, 3, .., 27.
- The series orders by tier (kSeriesBound, kSeriesOrderDouble, kSeriesOrderFloat): the terms of
  Front above each order, summed to degree 40 (the rest is below 1e-30 of Front here), are below
  eps/5 (eps of double, of float) of the smaller of Front and Back (Back = Opacity - Front carries
  Front's truncation) at the tier's bound and at five points inside it, over 101 splits of a + c
  into a and c, and each order is the smallest that is; each has its own case in the switch.
- Back = Opacity - Front (the header takes Back so) is at least 0.269 of the opacity for
  a + c <= 2, so that difference loses at most a few ulps.
- The thick branch with b = c - a < 0: the subtracted part zeta F(C) of F(A) - zeta F(C) is at most
  0.21 of F(A) for a + c > 4 (no cancellation), on a grid of a + c from 4 to 1000 and c/a from 0
  to 1 - 1e-6.

It prints what it measured (the largest truncation per tier in units of eps, the smallest order
that would do, the least Back/Opacity, the largest ratio of the Dawson branch), so that the numbers
in the document can be rerun:

    ZOO_SEGMENT_HEADER=Rendering/zooSegmentIntegral.h python3 Testing/Python/test_segment_series.py
"""
import math
import os
import re
import sys
import unittest
from decimal import Decimal, localcontext
from fractions import Fraction

HEADER = os.environ.get(
    "ZOO_SEGMENT_HEADER",
    os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "Rendering",
                 "zooSegmentIntegral.h"))
DEGREE = 40          # the exact series is summed to this total degree
DIGITS = 60          # decimal digits of the evaluations
EPS_DOUBLE = Fraction(1, 2 ** 52)
EPS_FLOAT = Fraction(1, 2 ** 23)


def read_header():
    with open(HEADER, encoding="utf-8") as f:
        text = f.read()
    # Comments out, so that only the literals are left between the braces.
    code = re.sub(r"//[^\n]*", "", text)

    def table(name):
        m = re.search(r"constexpr\s+(?:double|int)\s+" + name + r"\[\]\s*=\s*\{([^}]*)\}", code)
        if not m:
            raise ValueError(f"{HEADER}: no table {name}")
        return [v.strip() for v in m.group(1).split(",") if v.strip()]

    degree = re.search(r"constexpr\s+int\s+kSeriesDegree\s*=\s*(\d+)\s*;", code)
    if not degree:
        raise ValueError(f"{HEADER}: no kSeriesDegree")
    return {
        "degree": int(degree.group(1)),
        "front": table("kFrontSeries"),
        "dawson": table("kDawsonSeries"),
        "rybicki": table("kRybickiWeights"),
        "bounds": [Decimal(v) for v in table("kSeriesBound")],
        "order_double": [int(v) for v in table("kSeriesOrderDouble")],
        "order_float": [int(v) for v in table("kSeriesOrderFloat")],
        "cases": {int(n) for n, m in
                  re.findall(r"case\s+(\d+):\s*front\s*=\s*SeriesOfOrder<(\d+)>", code)
                  if n == m},
    }


def front_coefficients(degree):
    """{(k, m): the exact coefficient of a^k c^m in Front}, total degree 1 .. degree.

    int_0^1 E^n = sum_j C(n, j) a^(n-j) ((c - a)/2)^j / (n + j + 1), and (c - a)^j expands by the
    binomial theorem."""
    coef = {}
    for n in range(1, degree + 1):
        sign = Fraction((-1) ** (n + 1), math.factorial(n))
        for j in range(n + 1):
            base = sign * math.comb(n, j) / Fraction(2 ** j * (n + j + 1))
            for i in range(j + 1):
                key = (n - i, i)  # a^(n - j) (-a)^(j - i) c^i
                coef[key] = coef.get(key, 0) + base * math.comb(j, i) * (-1) ** (j - i)
    return coef


def to_decimal(x):
    return Decimal(x.numerator) / Decimal(x.denominator)


def homogeneous_parts(coef_dec, a, c):
    """H[d] = the sum of Front's terms of total degree d at (a, c), d = 0 .. DEGREE."""
    pa = [Decimal(1)]
    pc = [Decimal(1)]
    for _ in range(DEGREE):
        pa.append(pa[-1] * a)
        pc.append(pc[-1] * c)
    parts = [Decimal(0)] * (DEGREE + 1)
    for (k, m), v in coef_dec.items():
        parts[k + m] += v * pa[k] * pc[m]
    return parts


def dawson(x):
    """Dawson's F(x) = exp(-x^2) int_0^x exp(t^2) dt, x >= 0, to well over 40 digits."""
    if x == 0:
        return Decimal(0)
    if x <= 10:
        # sum_n (-1)^n 2^n x^(2n+1) / (2n+1)!!: terms up to exp(x^2) < 1e44, so 110 digits leave
        # over 60.
        with localcontext() as ctx:
            ctx.prec = 110
            x2 = x * x
            term = x
            total = x
            n = 0
            while True:
                n += 1
                term = -term * 2 * x2 / (2 * n + 1)
                total += term
                if abs(term) < abs(total) * Decimal(10) ** -70:
                    break
            return +total
    # F(x) ~ 1/(2x) sum_n (2n-1)!!/(2x^2)^n, cut at its smallest term (below exp(-x^2) ~ 1e-43).
    r = 1 / (2 * x * x)
    term = Decimal(1)
    total = Decimal(1)
    n = 0
    while True:
        n += 1
        nxt = term * (2 * n - 1) * r
        if nxt >= term:
            break
        term = nxt
        total += term
        if term < Decimal(10) ** -(DIGITS - 5):
            break
    return total / (2 * x)


class SegmentSeries(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.h = read_header()
        cls.exact = front_coefficients(DEGREE)

    def test_front_coefficients(self):
        n = self.h["degree"]
        stored = self.h["front"]
        self.assertEqual(len(stored), (n + 1) * (n + 2) // 2, "one value per a^k c^m, k + m <= degree")
        worst = Fraction(0)
        at = 0
        for m in range(n + 1):
            for k in range(n + 1 - m):
                value = Fraction(Decimal(stored[at]))
                exact = self.exact[(k, m)] if (k, m) in self.exact else Fraction(0)
                at += 1
                if exact == 0:
                    self.assertEqual(value, 0, f"a^{k} c^{m}: exactly 0")
                    continue
                error = abs(value - exact) / abs(exact)
                worst = max(worst, error)
                self.assertLess(error, Fraction(1, 10 ** 20), f"a^{k} c^{m}: {stored[at - 1]}")
        print(f"kFrontSeries: {at} coefficients, largest relative difference from the exact "
              f"rationals {float(worst):.2e}")
        # The leading terms the document quotes: (2a + c)/6 - (8a^2 + 9ac + 3c^2)/120.
        self.assertEqual(self.exact[(1, 0)], Fraction(2, 6))
        self.assertEqual(self.exact[(0, 1)], Fraction(1, 6))
        self.assertEqual(self.exact[(2, 0)], Fraction(-8, 120))
        self.assertEqual(self.exact[(1, 1)], Fraction(-9, 120))
        self.assertEqual(self.exact[(0, 2)], Fraction(-3, 120))

    def test_dawson_and_rybicki_constants(self):
        for n, v in enumerate(self.h["dawson"]):
            exact = Fraction(1, math.factorial(n) * (2 * n + 1))
            self.assertLess(abs(Fraction(Decimal(v)) - exact) / exact, Fraction(1, 10 ** 20),
                            f"kDawsonSeries[{n}]")
        with localcontext() as ctx:
            ctx.prec = DIGITS
            for i, v in enumerate(self.h["rybicki"]):
                t = Decimal(2 * i + 1) / 4
                exact = (-(t * t)).exp()
                self.assertLess(abs(Decimal(v) - exact) / exact, Decimal("1e-19"),
                                f"kRybickiWeights[{i}]")

    def test_series_orders_and_back_share(self):
        bounds = self.h["bounds"]
        orders = {"double": self.h["order_double"], "float": self.h["order_float"]}
        self.assertEqual(len(bounds), len(orders["double"]))
        self.assertEqual(len(bounds), len(orders["float"]))
        self.assertTrue(all(b1 < b2 for b1, b2 in zip(bounds, bounds[1:])), "bounds increase")
        self.assertTrue(max(orders["double"] + orders["float"]) <= self.h["degree"])
        # Every order in the tables has its own case in SeriesWeights' switch (one without
        # would silently take the full degree).
        cases = self.h["cases"] | {self.h["degree"]}  # the default case: the full degree
        for n in set(orders["double"] + orders["float"]):
            self.assertIn(n, cases, f"SeriesWeights has a case for order {n}")
        eps = {"double": to_decimal(EPS_DOUBLE), "float": to_decimal(EPS_FLOAT)}
        least_back = None
        with localcontext() as ctx:
            ctx.prec = DIGITS
            coef = {key: to_decimal(v) for key, v in self.exact.items()}
            previous = Decimal(0)
            print("tier bound | worst truncation / eps (double, float) | smallest order that "
                  "would do (double, float)")
            for t, bound in enumerate(bounds):
                # The bound and five points log-spaced inside the tier (from a tenth of the bound
                # in the first).
                low = previous if previous > 0 else bound / 10
                points = [low * (bound / low) ** (Decimal(i) / 5) for i in range(1, 6)]
                worst = {"double": Decimal(0), "float": Decimal(0)}
                needed = {"double": 0, "float": 0}
                for s in points:
                    for i in range(101):
                        a = s * i / 100
                        c = s - a
                        parts = homogeneous_parts(coef, a, c)
                        front = sum(parts)
                        opacity = 1 - (-s / 2).exp()
                        back = opacity - front
                        # Back = Opacity - Front carries Front's truncation: relative to the
                        # smaller of the two.
                        weight = min(front, back)
                        # Truncation after each order: the sum of the parts above it.
                        tails = [Decimal(0)] * (DEGREE + 2)
                        for d in range(DEGREE, -1, -1):
                            tails[d] = tails[d + 1] + parts[d]
                        for kind in ("double", "float"):
                            n = orders[kind][t]
                            worst[kind] = max(worst[kind], abs(tails[n + 1]) / weight / eps[kind])
                            order = 1
                            while abs(tails[order + 1]) / weight >= eps[kind] / 5:
                                order += 1
                            needed[kind] = max(needed[kind], order)
                        share = back / opacity
                        if least_back is None or share < least_back[0]:
                            least_back = (share, a, c)
                print(f"  {bound} | {float(worst['double']):.3f}, {float(worst['float']):.3f} | "
                      f"{needed['double']}, {needed['float']}  (header: "
                      f"{orders['double'][t]}, {orders['float'][t]})")
                for kind in ("double", "float"):
                    self.assertLess(worst[kind], Decimal("0.2"),
                                    f"{kind} order {orders[kind][t]} up to a + c = {bound}")
                    self.assertEqual(orders[kind][t], needed[kind],
                                     f"{kind} up to a + c = {bound}: the smallest order that does")
                previous = bound
        share, a, c = least_back
        print(f"Back / Opacity for a + c <= {bounds[-1]}: at least {float(share):.4f} "
              f"(a = {float(a):.4g}, c = {float(c):.4g})")
        self.assertGreaterEqual(share, Decimal("0.269"))

    def test_dawson_branch_without_cancellation(self):
        worst = (Decimal(0), None, None)
        with localcontext() as ctx:
            ctx.prec = DIGITS
            sums = [Decimal(v) for v in ("4", "4.25", "4.5", "5", "6", "8", "12", "20", "50", "100",
                                         "1000")]
            ratios = [Decimal(v) for v in ("0", "0.001", "0.01", "0.05", "0.1", "0.2", "0.3", "0.4",
                                           "0.5", "0.6", "0.7", "0.8", "0.9", "0.95", "0.99",
                                           "0.999", "0.999999")]
            for s in sums:
                for q in ratios:  # c = q a, so b = c - a < 0
                    a = s / (1 + q)
                    c = s - a
                    r = (2 * (a - c)).sqrt()
                    zeta = (-s / 2).exp()
                    share = zeta * dawson(c / r) / dawson(a / r)
                    if share > worst[0]:
                        worst = (share, a, c)
        share, a, c = worst
        print(f"Dawson branch (a + c > 4, c < a): zeta F(C) at most {float(share):.4f} of F(A) "
              f"(a = {float(a):.4g}, c = {float(c):.4g})")
        self.assertLessEqual(share, Decimal("0.21"))
        self.assertGreater(share, Decimal("0.1"), "the grid reaches the worst case near a + c = 4")

    def test_dawson_reference(self):
        # The decimal Dawson against values known to 15 digits, both of its methods.
        with localcontext() as ctx:
            ctx.prec = DIGITS
            for x, value in (("0.5", 0.4244363835020223), ("1", 0.5380795069127684),
                             ("3", 0.1782710306105583), ("12", 0.04181287645398826)):
                self.assertAlmostEqual(float(dawson(Decimal(x))), value, delta=1e-15 * value)


if __name__ == "__main__":
    sys.stdout.reconfigure(line_buffering=True)
    unittest.main(verbosity=2)
