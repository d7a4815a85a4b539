// Tests zooSegmentIntegral.h, the one emission-absorption segment integrator, against
// independent long double quadrature:
// - LinearSegmentWeights<double> (and the float path, LinearSegmentWeights<float>) over a and c
//   in 1e-8 .. 1e4, 4 values a decade, both zero, equal and nearly equal (c = a (1 +- 1e-12,
//   1e-9, 1e-6, 1e-3)); the quadrature is itself checked against the b = 0 closed form and
//   against itself with every panel halved;
// - IntegrateLinearSegment against brute-force quadrature of the emission-absorption integral;
// - Erfcx and Dawson against quadrature of their integral definitions.
// The measured maximum relative errors are printed (Documents/segment-integral.md quotes them).
#include "zooPsiTable.h"
#include "zooSegmentIntegral.h"
#include "zooTestSupport.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using LD = long double;

// --- Gauss-Legendre, 20 points, on [0, 1], computed here by Newton's method in long double ---
struct Gauss
{
  static constexpr int N = 20;
  LD Node[N];   // in (0, 1), ascending; Node[N-1-i] = 1 - Node[i]
  LD Weight[N]; // sum 1

  Gauss()
  {
    const LD pi = 3.141592653589793238462643383279502884L;
    for (int i = 0; i < N / 2; ++i)
    {
      LD x = std::cos(pi * (i + 0.75L) / (N + 0.5L)); // root of P_N in (-1, 1), descending
      LD dp = 0;
      for (int it = 0; it < 100; ++it)
      {
        LD p0 = 1, p1 = x;
        for (int k = 2; k <= N; ++k)
        {
          const LD p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = N * (x * p1 - p0) / (x * x - 1);
        const LD dx = p1 / dp;
        x -= dx;
        if (std::fabs(dx) < 1e-21L)
        {
          break;
        }
      }
      // Recompute the derivative at the converged root for the weight.
      LD p0 = 1, p1 = x;
      for (int k = 2; k <= N; ++k)
      {
        const LD p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = N * (x * p1 - p0) / (x * x - 1);
      const LD w = 1 / ((1 - x * x) * dp * dp); // weight on [0, 1] (half of that on [-1, 1])
      // x in (0,1) of [-1,1]; on [0,1]: (1 -+ x)/2, both exactly symmetric.
      this->Node[i] = (1 - x) / 2;
      this->Node[N - 1 - i] = (1 + x) / 2;
      this->Weight[i] = this->Weight[N - 1 - i] = w;
    }
  }
};

const Gauss& GL()
{
  static const Gauss g;
  return g;
}

// --- The reference weights of a segment, by quadrature in x over [0, 1] ---
// Panels graded geometrically (ratio 2) towards both ends, down to 2^-levels; `split` halves
// every panel (the quadrature's own convergence check). Each node carries x and y = 1 - x, both
// accurate, so that
//   E(x)        = a x (1 + y)/2 + c x^2/2           (optical depth in front of x)
//   E(1) - E(x) = a y^2/2 + c y (1 + x)/2           (optical depth behind x)
// have no cancellation, and
//   Front = int -expm1(-E(x)) dx,   Back = int exp(-E(x)) * -expm1(-(E(1) - E(x))) dx
// have positive integrands that never subtract nearly equal numbers.
struct RefWeights
{
  LD Front, Back, Transmittance, Opacity;
};

template <class F>
void ForEachNode(int levels, bool split, F&& f)
{
  const Gauss& g = GL();
  // Panels as [lo, hi] in `near0` coordinates: for the lower half, x itself; for the upper half
  // the distance y from 1.
  auto panel = [&](LD lo, LD hi, bool upper) {
    const int parts = split ? 2 : 1;
    for (int p = 0; p < parts; ++p)
    {
      const LD l = lo + (hi - lo) * p / parts;
      const LD w = (hi - lo) / parts;
      for (int i = 0; i < Gauss::N; ++i)
      {
        const LD t = l + w * g.Node[i]; // accurate: l, w are exact binary fractions here
        if (upper)
        {
          f(1 - t, t, w * g.Weight[i]);
        }
        else
        {
          f(t, 1 - t, w * g.Weight[i]);
        }
      }
    }
  };
  // Lower half: [0, 2^-levels], [2^-levels, 2^-(levels-1)], ..., [1/4, 1/2].
  panel(0, std::ldexp(1.0L, -levels), false);
  for (int k = levels; k >= 2; --k)
  {
    panel(std::ldexp(1.0L, -k), std::ldexp(1.0L, -k + 1), false);
  }
  // Upper half, by the distance from 1: [1/4, 1/2] ... [0, 2^-levels].
  for (int k = 2; k <= levels; ++k)
  {
    panel(std::ldexp(1.0L, -k), std::ldexp(1.0L, -k + 1), true);
  }
  panel(0, std::ldexp(1.0L, -levels), true);
}

RefWeights Reference(LD a, LD c, bool split = false)
{
  LD front = 0, back = 0;
  ForEachNode(40, split, [&](LD x, LD y, LD w) {
    const LD inFront = a * x * (1 + y) / 2 + c * x * x / 2;
    const LD behind = a * y * y / 2 + c * y * (1 + x) / 2;
    front += w * -std::expm1(-inFront);
    back += w * std::exp(-inFront) * -std::expm1(-behind);
  });
  RefWeights r;
  r.Front = front;
  r.Back = back;
  r.Transmittance = std::exp(-(a + c) / 2);
  r.Opacity = -std::expm1(-(a + c) / 2);
  return r;
}

// The b = 0 closed form in long double, without cancellation (series for small a).
RefWeights ConstantReference(LD a)
{
  RefWeights r;
  r.Transmittance = std::exp(-a);
  r.Opacity = -std::expm1(-a);
  if (a < 0.5L)
  {
    // 1 - Psi = sum_{n>=1} (-1)^(n+1) a^n/(n+1)!, Psi - zeta = e^-a sum_{n>=2} a^(n-1)/n!.
    LD f = 0, b = 0, term = 1; // term = a^n / (n+1)!
    for (int n = 1; n < 60; ++n)
    {
      term *= a / (n + 1);
      f += (n % 2 ? term : -term);
      b += term; // a^n/(n+1)! = a^(m-1)/m! with m = n + 1
    }
    r.Front = f;
    r.Back = std::exp(-a) * b;
  }
  else
  {
    const LD psi = -std::expm1(-a) / a;
    r.Front = 1 - psi;
    r.Back = psi - std::exp(-a);
  }
  return r;
}

double RelErr(LD got, LD ref)
{
  if (ref == 0)
  {
    return got == 0 ? 0.0 : std::numeric_limits<double>::infinity();
  }
  return static_cast<double>(std::fabs((got - ref) / ref));
}

// A number for a message, with its exponent.
std::string Sci(double v)
{
  char text[32];
  std::snprintf(text, sizeof(text), "%.3e", v);
  return text;
}

std::string Describe(const char* what, double a, double c, double err)
{
  std::ostringstream s;
  s.precision(17);
  s << what << " at a = " << a << ", c = " << c << ": relative error " << err;
  return s.str();
}

// --- Weights sweep ---
void TestWeights()
{
  std::vector<double> grid = { 0.0 };
  for (int i = 0; i <= 48; ++i)
  {
    // Float-representable, so that the float path sees the same inputs.
    grid.push_back(static_cast<float>(std::pow(10.0, -8 + i / 4.0)));
  }
  std::vector<std::pair<double, double>> cases;
  for (double a : grid)
  {
    for (double c : grid)
    {
      if (a != 0 || c != 0)
      {
        cases.emplace_back(a, c);
      }
    }
  }
  // Either side of every switch of the implementation (its series tiers, the same tiers in the
  // two pieces of the band 2 .. 4, and the closed forms at a + c = 4), for several shares of a in
  // a + c.
  std::vector<double> switches;
  for (double bound : zoo::segment_detail::kSeriesBound)
  {
    switches.push_back(bound);
    if (bound > 1.0)
    {
      switches.push_back(2 * bound); // the pieces of the two-piece band reach this tier
    }
  }
  for (double s : switches)
  {
    for (double share : { 0.0, 0.01, 0.3, 0.5, 0.7, 0.99, 1.0 })
    {
      for (double side : { 1 - 1e-9, 1 + 1e-9 })
      {
        cases.emplace_back(s * side * share, s * side * (1 - share));
      }
    }
  }
  for (double a : grid)
  {
    for (double d : { 1e-12, 1e-9, 1e-6, 1e-3 })
    {
      if (a != 0)
      {
        cases.emplace_back(a, a * (1 + d));
        cases.emplace_back(a, a * (1 - d));
      }
    }
  }

  // The quadrature against the b = 0 closed form, and against itself with halved panels.
  double closedFormDiff = 0, halvedDiff = 0;
  for (double a : grid)
  {
    const RefWeights q = Reference(a, a);
    const RefWeights e = ConstantReference(a);
    if (a != 0)
    {
      closedFormDiff = std::max({ closedFormDiff, RelErr(q.Front, e.Front),
        RelErr(q.Back, e.Back) });
    }
  }
  for (std::size_t i = 0; i < cases.size(); i += 7)
  {
    const RefWeights q = Reference(cases[i].first, cases[i].second);
    const RefWeights h = Reference(cases[i].first, cases[i].second, true);
    halvedDiff = std::max({ halvedDiff, RelErr(q.Front, h.Front), RelErr(q.Back, h.Back) });
  }
  std::printf("quadrature check: vs b=0 closed form %.2e, vs halved panels %.2e\n",
    closedFormDiff, halvedDiff);
  ZOO_CHECK(closedFormDiff < 1e-17, "the quadrature reproduces the b = 0 closed form");
  ZOO_CHECK(halvedDiff < 1e-17, "the quadrature is converged (halved panels agree)");

  // Both paths, in every case.
  double worstD[4] = { 0, 0, 0, 0 }; // Front, Back, Transmittance, Opacity
  double worstF[4] = { 0, 0, 0, 0 };
  double whereD[4][2] = {}, whereF[4][2] = {};
  auto track = [](double* worst, double (*where)[2], int k, double err, double a, double c) {
    if (err > worst[k] || std::isnan(err))
    {
      worst[k] = std::isnan(err) ? std::numeric_limits<double>::infinity() : err;
      where[k][0] = a;
      where[k][1] = c;
    }
  };
  for (const auto& ac : cases)
  {
    const double a = ac.first, c = ac.second;
    const RefWeights r = Reference(a, c);
    const zoo::SegmentWeights<double> w = zoo::LinearSegmentWeights(a, c);
    track(worstD, whereD, 0, RelErr(w.Front, r.Front), a, c);
    track(worstD, whereD, 1, RelErr(w.Back, r.Back), a, c);
    if (r.Transmittance > 1e-300L)
    {
      track(worstD, whereD, 2, RelErr(w.Transmittance, r.Transmittance), a, c);
    }
    track(worstD, whereD, 3, RelErr(w.Opacity, r.Opacity), a, c);

    // The float path on the float-rounded inputs (the reference at exactly those).
    const float af = static_cast<float>(a), cf = static_cast<float>(c);
    const RefWeights rf = (af == a && cf == c) ? r : Reference(af, cf);
    const zoo::SegmentWeights<float> f = zoo::LinearSegmentWeights(af, cf);
    track(worstF, whereF, 0, RelErr(f.Front, rf.Front), af, cf);
    track(worstF, whereF, 1, RelErr(f.Back, rf.Back), af, cf);
    if (rf.Transmittance > 1e-30L) // well inside float's normal range
    {
      track(worstF, whereF, 2, RelErr(f.Transmittance, rf.Transmittance), af, cf);
    }
    track(worstF, whereF, 3, RelErr(f.Opacity, rf.Opacity), af, cf);
  }
  const char* names[4] = { "Front", "Back", "Transmittance", "Opacity" };
  std::printf("LinearSegmentWeights over %zu (a, c) cases, max relative error:\n", cases.size());
  for (int k = 0; k < 4; ++k)
  {
    std::printf("  %-13s double %.2e (a=%.3g c=%.3g)  float %.2e (a=%.3g c=%.3g)\n", names[k],
      worstD[k], whereD[k][0], whereD[k][1], worstF[k], whereF[k][0], whereF[k][1]);
  }
  // The double path: at most 1e-6 is required; Documents/segment-integral.md states 4e-15.
  for (int k = 0; k < 4; ++k)
  {
    ZOO_CHECK(worstD[k] <= 1e-6, Describe(names[k], whereD[k][0], whereD[k][1], worstD[k]));
    ZOO_CHECK(worstD[k] <= 4e-15, Describe(names[k], whereD[k][0], whereD[k][1], worstD[k]));
  }
  // The float path: the bounds stated in Documents/segment-integral.md.
  const double floatBound[4] = { 1e-6, 1e-6, 2.5e-7, 2.5e-7 };
  for (int k = 0; k < 4; ++k)
  {
    ZOO_CHECK(worstF[k] <= floatBound[k],
      Describe((std::string("float ") + names[k]).c_str(), whereF[k][0], whereF[k][1], worstF[k]));
  }

  // Edge inputs: nothing, negative and NaN count as 0, infinity makes the segment opaque.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& ac : { std::make_pair(0.0, 0.0), std::make_pair(-1.0, -2.0),
         std::make_pair(nan, 0.0), std::make_pair(0.0, nan) })
  {
    const zoo::SegmentWeights<double> w = zoo::LinearSegmentWeights(ac.first, ac.second);
    ZOO_CHECK(w.Front == 0 && w.Back == 0 && w.Transmittance == 1 && w.Opacity == 0,
      "an empty segment has no weight");
  }
  {
    const zoo::SegmentWeights<double> w = zoo::LinearSegmentWeights(-1.0, 1.0);
    const zoo::SegmentWeights<double> z = zoo::LinearSegmentWeights(0.0, 1.0);
    ZOO_CHECK(w.Front == z.Front && w.Back == z.Back, "a negative depth counts as 0");
  }
  for (const auto& ac : { std::make_pair(inf, 1.0), std::make_pair(1.0, inf),
         std::make_pair(inf, inf), std::make_pair(1e308, 1e308) })
  {
    const zoo::SegmentWeights<double> w = zoo::LinearSegmentWeights(ac.first, ac.second);
    ZOO_CHECK(w.Front == 1 && w.Back == 0 && w.Transmittance == 0 && w.Opacity == 1,
      "an infinitely thick segment is opaque at its front");
  }
}

// --- IntegrateLinearSegment against brute force ---
// The transfer function in long double, independently of the header.
struct RefTF
{
  std::vector<LD> V, R, G, B, T;
  void Eval(LD s, LD rgb[3], LD& tau) const
  {
    const std::vector<LD>* ch[4] = { &R, &G, &B, &T };
    LD out[4];
    for (int k = 0; k < 4; ++k)
    {
      const std::vector<LD>& y = *ch[k];
      if (s <= V.front())
      {
        out[k] = y.front();
      }
      else if (s >= V.back())
      {
        out[k] = y.back();
      }
      else
      {
        std::size_t i = 1;
        while (V[i] < s)
        {
          ++i;
        }
        const LD t = (s - V[i - 1]) / (V[i] - V[i - 1]);
        out[k] = y[i - 1] * (1 - t) + y[i] * t;
      }
    }
    rgb[0] = out[0];
    rgb[1] = out[1];
    rgb[2] = out[2];
    tau = out[3];
  }
};

// int_0^L C(s(t)) tau(s(t)) exp(-int_0^t tau) dt and -expm1(-int_0^L tau), with s linear from
// sFront to sBack, by 20-point Gauss on 64 equal panels between consecutive kinks (the places
// where s(t) crosses a breakpoint); the optical depth up to each node by the trapezoid rule on
// the same partition, exact because tau is linear between kinks.
void BruteForce(const RefTF& tf, LD sF, LD sB, LD L, LD rgba[4])
{
  rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0;
  if (L <= 0)
  {
    return;
  }
  std::vector<LD> kinks = { 0, 1 }; // in t/L
  if (sF != sB)
  {
    for (LD v : tf.V)
    {
      const LD t = (v - sF) / (sB - sF);
      if (t > 0 && t < 1)
      {
        kinks.push_back(t);
      }
    }
  }
  std::sort(kinks.begin(), kinks.end());
  auto scalar = [&](LD u) { return sF + (sB - sF) * u; };
  const Gauss& g = GL();
  LD depth = 0; // optical depth at the start of the current panel
  for (std::size_t k = 0; k + 1 < kinks.size(); ++k)
  {
    const int panels = 64;
    for (int p = 0; p < panels; ++p)
    {
      const LD u0 = kinks[k] + (kinks[k + 1] - kinks[k]) * p / panels;
      const LD u1 = kinks[k] + (kinks[k + 1] - kinks[k]) * (p + 1) / panels;
      LD rgb0[3], tau0, rgb1[3], tau1;
      tf.Eval(scalar(u0), rgb0, tau0);
      tf.Eval(scalar(u1), rgb1, tau1);
      for (int i = 0; i < Gauss::N; ++i)
      {
        const LD u = u0 + (u1 - u0) * g.Node[i];
        LD rgb[3], tau;
        tf.Eval(scalar(u), rgb, tau);
        const LD at = depth + (u - u0) * L * (tau0 + tau) / 2;
        const LD w = (u1 - u0) * L * g.Weight[i] * tau * std::exp(-at);
        for (int c = 0; c < 3; ++c)
        {
          rgba[c] += w * rgb[c];
        }
      }
      depth += (u1 - u0) * L * (tau0 + tau1) / 2;
    }
  }
  rgba[3] = -std::expm1(-depth);
}

void TestIntegrateLinearSegment()
{
  zoo::LinearTransferFunction tf;
  tf.Values = { -0.2, 0.1, 0.25, 0.4, 0.55, 0.7, 1.0 };
  tf.Red = { 0.9, 0.1, 0.5, 1.0, 0.0, 0.3, 0.8 };
  tf.Green = { 0.2, 0.8, 0.4, 0.0, 0.6, 0.9, 0.1 };
  tf.Blue = { 0.0, 0.3, 0.7, 0.2, 0.9, 0.5, 0.4 };
  tf.Extinction = { 0.5, 2.0, 0.0, 4.0, 1.0, 0.25, 3.0 };
  RefTF ref;
  for (std::size_t i = 0; i < tf.Values.size(); ++i)
  {
    ref.V.push_back(tf.Values[i]);
    ref.R.push_back(tf.Red[i]);
    ref.G.push_back(tf.Green[i]);
    ref.B.push_back(tf.Blue[i]);
    ref.T.push_back(tf.Extinction[i]);
  }

  // Evaluate: at, between and beyond the breakpoints.
  for (double s : { -1.0, -0.2, 0.0, 0.1, 0.33, 0.4, 0.999, 1.0, 2.0 })
  {
    double rgb[3], tau;
    LD rrgb[3], rtau;
    tf.Evaluate(s, rgb, tau);
    ref.Eval(s, rrgb, rtau);
    ZOO_CHECK(std::fabs(rgb[0] - rrgb[0]) < 1e-15 && std::fabs(rgb[1] - rrgb[1]) < 1e-15 &&
        std::fabs(rgb[2] - rrgb[2]) < 1e-15 && std::fabs(tau - rtau) < 1e-15,
      "LinearTransferFunction::Evaluate at s = " + std::to_string(s));
  }

  struct Case
  {
    double Front, Back, Length;
    const char* What;
  };
  const Case cases[] = {
    { 0.05, 0.9, 1.7, "rising through five breakpoints" },
    { 0.9, 0.05, 1.7, "falling through five breakpoints" },
    { -0.5, 1.5, 0.8, "from beyond one end to beyond the other" },
    { 1.5, -0.5, 0.8, "the same, falling" },
    { 0.1, 0.7, 2.5, "from one breakpoint to another" },
    { 0.26, 0.39, 3.0, "inside one piece" },
    { 0.33, 0.33, 1.3, "constant scalar" },
    { 0.4, 0.4, 1.3, "constant scalar at a breakpoint" },
    { 0.25, 0.25, 0.5, "constant scalar where the extinction is zero" },
    { 0.05, 0.9, 1e-7, "a very thin segment" },
    { 0.9, 0.05, 40.0, "a thick segment" },
  };
  double worst = 0;
  for (const Case& k : cases)
  {
    double got[4];
    LD want[4];
    zoo::IntegrateLinearSegment(tf, k.Front, k.Back, k.Length, got);
    BruteForce(ref, k.Front, k.Back, k.Length, want);
    for (int c = 0; c < 4; ++c)
    {
      const double err = RelErr(got[c], want[c]);
      worst = std::max(worst, err);
      ZOO_CHECK(err <= 1e-9,
        std::string("IntegrateLinearSegment, ") + k.What + ", channel " + std::to_string(c) +
          ": relative error " + Sci(err));
    }
  }
  std::printf("IntegrateLinearSegment vs brute force: max relative error %.2e\n", worst);

  // Zero length: exactly nothing.
  double none[4] = { 1, 1, 1, 1 };
  zoo::IntegrateLinearSegment(tf, 0.05, 0.9, 0.0, none);
  ZOO_CHECK(none[0] == 0 && none[1] == 0 && none[2] == 0 && none[3] == 0, "zero length");
  // A constant scalar in a uniform medium is the constant-colour closed form.
  double uniform[4];
  zoo::IntegrateLinearSegment(tf, 2.0, 2.0, 0.5, uniform);
  const double alpha = -std::expm1(-3.0 * 0.5);
  ZOO_CHECK(std::fabs(uniform[3] - alpha) <= 4e-15 * alpha &&
      std::fabs(uniform[0] - 0.8 * alpha) <= 4e-15 * alpha &&
      std::fabs(uniform[2] - 0.4 * alpha) <= 4e-15 * alpha,
    "constant colour and extinction: rgb = C alpha");
}

// --- Erfcx and Dawson against quadrature of their definitions ---
// int_lo^hi f, panels graded geometrically (ratio 2) towards lo, each split further into
// pieces over which `phase` (the exponent of f's decay) changes by at most 2.
LD GradedIntegral(const std::function<LD(LD)>& f, const std::function<LD(LD)>& phase, LD lo,
  LD hi)
{
  const Gauss& g = GL();
  LD sum = 0;
  LD right = hi;
  for (int k = 0; k <= 80; ++k)
  {
    const LD left = (k == 80) ? lo : lo + (hi - lo) * std::ldexp(1.0L, -k - 1);
    const int parts =
      1 + static_cast<int>(std::min(1000.0L, std::fabs(phase(right) - phase(left)) / 2));
    for (int p = 0; p < parts; ++p)
    {
      const LD l = left + (right - left) * p / parts;
      const LD w = (right - left) / parts;
      for (int i = 0; i < Gauss::N; ++i)
      {
        sum += w * g.Weight[i] * f(l + w * g.Node[i]);
      }
    }
    right = left;
  }
  return sum;
}

// erfcx(x) = 2/sqrt(pi) int_0^inf exp(-t (t + 2x)) dt for x >= 0, and
// erfcx(x) = 2/sqrt(pi) exp(x^2) int_x^inf exp(-u^2) du for x < 0.
LD RefErfcx(LD x)
{
  const LD twoOverSqrtPi = 1.128379167095512573896158903121545172L;
  if (x >= 0)
  {
    const LD top = 110 / (x + std::sqrt(x * x + 110)); // phase 110: far below the target
    auto phase = [x](LD t) { return t * (t + 2 * x); };
    return twoOverSqrtPi *
      GradedIntegral([&](LD t) { return std::exp(-phase(t)); }, phase, 0, top);
  }
  // The Gaussian over [x, 11] (exp(-121) beyond), in panels of width 1/4.
  const Gauss& g = GL();
  LD sum = 0;
  for (LD l = x; l < 11; l += 0.25L)
  {
    const LD w = std::min(l + 0.25L, LD(11)) - l;
    for (int i = 0; i < Gauss::N; ++i)
    {
      const LD u = l + w * g.Node[i];
      sum += w * g.Weight[i] * std::exp(-u * u);
    }
  }
  return twoOverSqrtPi * std::exp(x * x) * sum;
}

// F(x) = int_0^x exp(-u (2x - u)) du for x >= 0 (substituting t = x - u).
LD RefDawson(LD x)
{
  if (x < 0)
  {
    return -RefDawson(-x);
  }
  auto phase = [x](LD u) { return u * (2 * x - u); };
  // Beyond phase 120 the rest is below exp(-120) x, negligible against F ~ 1/(2x) here.
  const LD top = x * x > 120 ? 120 / (x + std::sqrt(x * x - 120)) : x;
  return GradedIntegral([&](LD u) { return std::exp(-phase(u)); }, phase, 0, top);
}

void TestSpecialFunctions()
{
  // Spot values around every branch switch and far out.
  const double erfcxAt[] = { -26.6, -20.0, -5.0, -1.0, -1e-3, 0.0, 1e-8, 0.3, 1.0, 2.5, 5.0,
    11.999999, 12.0, 12.000001, 30.0, 100.0, 1e3, 1e6, 1e10 };
  const double dawsonAt[] = { 1e-8, 0.1, 0.5, 0.9241388730, 0.999999, 1.0, 1.000001, 2.0, 3.3,
    6.0, 9.999999, 10.0, 10.000001, 30.0, 1e3, 1e6, -0.7, -2.0, -15.0 };
  double worstE = 0, worstD = 0;
  for (double x : erfcxAt)
  {
    const double err = RelErr(zoo::Erfcx(x), RefErfcx(x));
    worstE = std::max(worstE, err);
    ZOO_CHECK(err <= 1e-13, "Erfcx(" + Sci(x) + "): relative error " + Sci(err));
  }
  for (double x : dawsonAt)
  {
    const double err = RelErr(zoo::Dawson(x), RefDawson(x));
    worstD = std::max(worstD, err);
    ZOO_CHECK(err <= 1e-13, "Dawson(" + Sci(x) + "): relative error " + Sci(err));
  }
  // A sweep over 1e-6 .. 1e6 of both signs (Erfcx only where the double range holds it).
  for (int i = 0; i <= 120; ++i)
  {
    const double x = std::pow(10.0, -6 + i / 10.0) * (1 + 1e-3 * (i % 7));
    for (double sx : { x, -x })
    {
      if (sx > -26.6)
      {
        worstE = std::max(worstE, RelErr(zoo::Erfcx(sx), RefErfcx(sx)));
      }
      worstD = std::max(worstD, RelErr(zoo::Dawson(sx), RefDawson(sx)));
    }
  }
  std::printf("Erfcx max relative error %.2e, Dawson %.2e\n", worstE, worstD);
  ZOO_CHECK(worstE <= 1e-14, "Erfcx over the sweep: " + Sci(worstE));
  ZOO_CHECK(worstD <= 1e-14, "Dawson over the sweep: " + Sci(worstD));

  // Exact cases: erfcx(0) = 1, F odd, erfcx -> +inf only beyond the double range.
  ZOO_CHECK(zoo::Erfcx(0.0) == 1 && zoo::Dawson(0.0) == 0);
  ZOO_CHECK(zoo::Dawson(-3.7) == -zoo::Dawson(3.7));
  ZOO_CHECK(std::isfinite(zoo::Erfcx(-26.6)) && std::isinf(zoo::Erfcx(-26.7)) &&
    std::isinf(zoo::Erfcx(-1e200)));
  ZOO_CHECK(zoo::Erfcx(std::numeric_limits<double>::infinity()) == 0 &&
    zoo::Dawson(std::numeric_limits<double>::infinity()) == 0);
  ZOO_CHECK(std::isnan(zoo::Erfcx(std::numeric_limits<double>::quiet_NaN())) &&
    std::isnan(zoo::Dawson(std::numeric_limits<double>::quiet_NaN())));
}
}

// --- The hardware projection's Psi table ---
// What a fragment reads (zooPsiTable.h; the shader interpolates the same texels in float) against
// the integrator it was sampled from, over optical depths 0 .. 1e5 at both ends: at most 1e-4
// absolute (a colour error of at most 1e-4 times the two ends' colour difference per piece).
void TestPsiTable()
{
  const int n = zoo::PsiTableSize;
  const std::vector<float> table = zoo::BuildPsiTable(n);
  double worst = 0, worstA = 0, worstC = 0;
  auto check = [&](double a, double c) {
    const double exact = 1 - zoo::LinearSegmentWeights<double>(a, c).Front;
    const double err = std::fabs(zoo::PsiFromTable(table, n, a, c) - exact);
    if (err > worst)
    {
      worst = err;
      worstA = a;
      worstC = c;
    }
  };
  std::vector<double> depths = { 0.0 };
  for (int e = -80; e <= 50; ++e)
  {
    depths.push_back(std::pow(10.0, e / 10.0));
  }
  for (double a : depths)
  {
    for (double c : depths)
    {
      check(a, c);
      check(a, a * (1 + 1e-3)); // nearly equal ends
    }
  }
  unsigned state = 4242;
  auto uniform = [&state]() {
    state = state * 1664525u + 1013904223u;
    return (state >> 8) / 16777216.0;
  };
  for (int k = 0; k < 200000; ++k)
  {
    check(std::pow(10.0, -8 + 13 * uniform()), std::pow(10.0, -8 + 13 * uniform()));
  }
  std::cout << "Psi table (" << n << "^2): largest error " << Sci(worst) << " at a = " << worstA
            << ", c = " << worstC << "\n";
  ZOO_CHECK(worst <= 1e-4);
  ZOO_CHECK(std::fabs(zoo::PsiFromTable(table, n, 0, 0) - 1) < 1e-7);
}

// --- Thin segments by the batch (the software projection's fast path) ---
// The series of each order N against the exact weights over a + c in [0, 2] and 21 splits into a
// and c: the error relative to Front and to Back within ThinSeriesRelativeBound (the proved
// bound) and so within any tolerance at depths up to ThinSeriesDepthLimit; the opacity
// polynomial of each degree within 2^-52 relative (plus rounding) up to its depth limit.
template <int N, int K>
void CheckThin(double& worstRatio, double& worstOpacity)
{
  const int degreeIndex = static_cast<int>(
    std::find(std::begin(zoo::kThinOpacityDegrees), std::end(zoo::kThinOpacityDegrees), K) -
    std::begin(zoo::kThinOpacityDegrees));
  const double opacityLimit = zoo::ThinOpacityDepthLimit(degreeIndex);
  for (int i = 0; i <= 400; ++i)
  {
    // Depths spread over [0, 2], denser near 0: 0, 2 * 10^(-8 + 8 i/400).
    const double s = i == 0 ? 0.0 : 2.0 * std::pow(10.0, -8.0 + 8.0 * i / 400.0);
    for (int k = 0; k <= 20; ++k)
    {
      const double a = s * k / 20.0, c = s - a;
      double front, back, opacity;
      zoo::ThinSegmentWeights<N, K>(a, c, front, back, opacity);
      const zoo::SegmentWeights<double> exact = zoo::LinearSegmentWeights<double>(a, c);
      if (s == 0.0)
      {
        ZOO_CHECK(front == 0.0 && back == 0.0 && opacity == 0.0, "thin weights of an empty segment");
        continue;
      }
      if (s <= opacityLimit)
      {
        const double e = std::fabs(opacity - exact.Opacity) / exact.Opacity;
        worstOpacity = std::max(worstOpacity, e);
        ZOO_CHECK(e <= std::ldexp(1.0, -52) + 4e-16,
          "ThinOpacity<" + std::to_string(K) + "> at a + c = " + Sci(s) + ": " + Sci(e));
      }
      if (K != zoo::kThinOpacityDegrees[zoo::kThinOpacityDegreeCount - 1])
      {
        continue; // the series is checked once per order, with the exact opacity
      }
      const double bound = zoo::ThinSeriesRelativeBound(s, N);
      // The rounding of the double evaluation (a few ulps of the larger weight) beside the bound.
      const double slack = 1e-14;
      const double ef = exact.Front > 0 ? std::fabs(front - exact.Front) / exact.Front : 0.0;
      const double eb = exact.Back > 0 ? std::fabs(back - exact.Back) / exact.Back : 0.0;
      const double ratio = std::max(ef, eb) / (bound + slack);
      worstRatio = std::max(worstRatio, ratio);
      ZOO_CHECK(ratio <= 1.0, "ThinSegmentWeights<" + std::to_string(N) + "> at a = " + Sci(a) +
          ", c = " + Sci(c) + ": error " + Sci(std::max(ef, eb)) + " above its bound " +
          Sci(bound));
    }
  }
}

template <int N>
void CheckThinOrder(double& worstRatio, double& worstOpacity)
{
  static_assert(zoo::kThinOpacityDegreeCount == 5, "one call per degree");
  CheckThin<N, zoo::kThinOpacityDegrees[0]>(worstRatio, worstOpacity);
  CheckThin<N, zoo::kThinOpacityDegrees[1]>(worstRatio, worstOpacity);
  CheckThin<N, zoo::kThinOpacityDegrees[2]>(worstRatio, worstOpacity);
  CheckThin<N, zoo::kThinOpacityDegrees[3]>(worstRatio, worstOpacity);
  CheckThin<N, zoo::kThinOpacityDegrees[4]>(worstRatio, worstOpacity);
}

void TestThinSegments()
{
  double worstRatio = 0, worstOpacity = 0;
  CheckThinOrder<1>(worstRatio, worstOpacity);
  CheckThinOrder<2>(worstRatio, worstOpacity);
  CheckThinOrder<3>(worstRatio, worstOpacity);
  CheckThinOrder<4>(worstRatio, worstOpacity);
  CheckThinOrder<5>(worstRatio, worstOpacity);
  CheckThinOrder<6>(worstRatio, worstOpacity);
  CheckThinOrder<7>(worstRatio, worstOpacity);
  CheckThinOrder<8>(worstRatio, worstOpacity);
  CheckThinOrder<9>(worstRatio, worstOpacity);
  CheckThinOrder<10>(worstRatio, worstOpacity);
  CheckThinOrder<11>(worstRatio, worstOpacity);
  CheckThinOrder<12>(worstRatio, worstOpacity);
  static_assert(zoo::kThinMaxOrder == 12, "every order checked");
  std::printf("Thin series: largest error / bound %.3f; thin opacity largest relative error %.2e\n",
    worstRatio, worstOpacity);
  // The bound is not vacuous: the worst case comes within a factor of 20 of it.
  ZOO_CHECK(worstRatio > 0.05, "the thin series' bound is close to what it bounds");

  // The depth limits: the bound holds at each, they grow with the order, and the last order and
  // degree reach the series' whole domain at the default budget.
  for (double r : { 5e-7, 5e-5, 5e-3 })
  {
    double previous = -1;
    for (int order = 1; order <= zoo::kThinMaxOrder; ++order)
    {
      const double limit = zoo::ThinSeriesDepthLimit(order, r);
      ZOO_CHECK(limit >= previous, "depth limits grow with the order");
      ZOO_CHECK(limit < 0 || zoo::ThinSeriesRelativeBound(limit, order) <= r,
        "the bound holds at the depth limit");
      ZOO_CHECK(zoo::ThinSeriesOrder(limit, r) <= order, "ThinSeriesOrder agrees with the limit");
      previous = limit;
    }
    ZOO_CHECK(zoo::ThinSeriesDepthLimit(zoo::kThinMaxOrder, r) == zoo::kThinMaxDepth,
      "the highest order covers a + c up to 2 at tolerance " + Sci(r));
  }
  ZOO_CHECK(zoo::ThinSeriesDepthLimit(3, 0.0) < 0 && zoo::ThinSeriesOrder(0.5, 0.0) < 0,
    "no thin series for a zero tolerance");
  ZOO_CHECK(zoo::ThinSeriesOrder(2.5, 1e-3) < 0 && zoo::ThinOpacityDegreeIndex(2.5) < 0,
    "no thin series beyond a + c = 2");
  ZOO_CHECK(zoo::ThinOpacityDepthLimit(zoo::kThinOpacityDegreeCount - 1) == zoo::kThinMaxDepth,
    "the highest opacity degree covers a + c up to 2");
}

int TestZooSegmentIntegral(int, char*[])
{
  TestThinSegments();
  TestPsiTable();
  TestSpecialFunctions();
  TestWeights();
  TestIntegrateLinearSegment();
  return zootest::Failures() == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
