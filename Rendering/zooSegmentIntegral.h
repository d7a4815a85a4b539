// The one emission-absorption segment integrator of ZooVolume (header only, plain C++).
//
// Why: every rendering path (the projected-cell mapper, the ray paths, the programs) must give
// the same colour for the same segment, and the textbook forms of this integral fail in double
// and far worse in float: erf/erfi forms overflow and cancel for thick segments, 1 - Psi and
// Psi - zeta by subtraction lose everything for thin ones. This header is the one place that
// gets it right; nothing else in the rendering paths integrates a segment. Documents/
// segment-integral.md gives the formulas, the branches and the measured errors.
// (zoo-reference keeps its own independent quadrature on purpose: it is the judge.)
//
// The model (../shared/docs/DESIGN.md, "The optical model"): along a segment of length D the
// extinction goes linearly from tau_f (front, nearest the eye) to tau_b; a = tau_f D,
// c = tau_b D, b = c - a, E(x) = a x + b x^2 / 2 for x in [0, 1],
//   Psi  = int_0^1 exp(-E(x)) dx,   zeta = exp(-(a + c) / 2),
//   Front = 1 - Psi,  Back = Psi - zeta,  Transmittance = zeta,  Opacity = 1 - zeta,
// and the premultiplied colour of the segment is C_f Front + C_b Back.
#ifndef zooSegmentIntegral_h
#define zooSegmentIntegral_h

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <vector>

#include "zooCompilerHints.h"


namespace zoo
{
namespace segment_detail
{
// The thin-segment series are complete up to total degree kSeriesDegree in a and c.
constexpr int kSeriesDegree = 19;

// Front = 1 - Psi = sum T[m][k] a^k c^m (the exact rationals, to 21 digits), stored by
// columns: column m holds k = 0 .. kSeriesDegree - m.
constexpr double kFrontSeries[] = {
  // c^0: a^0 .. a^19
  0.0, 3.33333333333333333333e-1, -6.66666666666666666667e-2, 9.52380952380952380952e-3,
  -1.05820105820105820106e-3, 9.62000962000962000962e-5, -7.4000074000074000074e-6,
  4.93333826667160000493e-7, -2.90196368627741176761e-8, 1.52734930856705882506e-9,
  -7.27309194555742297646e-11, 3.16221388937279259846e-12, -1.26488555574911703938e-13,
  4.68476131758932236809e-15, -1.61543493709976633382e-16, 5.21108044225731075427e-18,
  -1.57911528553251841039e-19, 4.51175795866433831539e-21, -1.21939404288225359875e-22,
  3.12665139200577845834e-24,
  // c^1: a^0 .. a^18
  1.66666666666666666667e-1, -7.5e-2, 1.72619047619047619048e-2, -2.68683862433862433862e-3,
  3.16783910533910533911e-4, -3.00986629111629111629e-5, 2.39657140698807365474e-6,
  -1.64295531368141662259e-7, 9.89120417473584398249e-9, -5.30925668464579314007e-10,
  2.57140918748945469359e-11, -1.13466477257472864097e-12, 4.59833334501303781442e-14,
  -1.72303365578821610756e-15, 6.00399954140691922957e-17, -1.95520562096628817976e-18,
  5.97619266548112332683e-20, -1.72102322033331360406e-21, 4.68534104416164051254e-23,
  // c^2: a^0 .. a^17
  -2.5e-2, 1.19047619047619047619e-2, -2.85218253968253968254e-3, 4.5770202020202020202e-4,
  -5.5290484977984977985e-5, 5.35922410922410922411e-6, -4.33952855253406723995e-7,
  3.01813228618407926973e-8, -1.83998178305378981702e-9, 9.98629858001302517324e-11,
  -4.88453470862835942535e-12, 2.17453388401196958523e-13, -8.8834379972756951082e-15,
  3.35310273554229786219e-16, -1.17625276731846486747e-17, 3.85415712110958436575e-19,
  -1.18478030530464219384e-20, 3.43004444351230195423e-22,
  // c^3: a^0 .. a^16
  2.97619047619047619048e-3, -1.44675925925925925926e-3, 3.52483164983164983165e-4,
  -5.73645104895104895105e-5, 7.01338591963591963592e-6, -6.86935932225454284278e-7,
  5.61378245161462395725e-8, -3.93653771003203100603e-9, 2.41765229111660163581e-10,
  -1.32095716453610799016e-11, 6.50064954907260268556e-13, -2.91025465720987926867e-14,
  1.19505643315370642527e-15, -4.53243940192763835572e-17, 1.59705092815439875331e-18,
  -5.25475228530335736565e-20, 1.62162773352790241607e-21,
  // c^4: a^0 .. a^15
  -2.89351851851851851852e-4, 1.42045454545454545455e-4, -3.49043317793317793318e-5,
  5.72344322344322344322e-6, -7.04470991120807297278e-7, 6.94198625478456489808e-8,
  -5.704448618709992119e-9, 4.02030023768593338298e-10, -2.48055318369925265434e-11,
  1.36113832113326648822e-12, -6.72506533370541283108e-14, 3.02190113092217057089e-15,
  -1.2452131907492288128e-16, 4.73806555061562786538e-18, -1.67462981618519135461e-19,
  5.52597215299901640339e-21,
  // c^5: a^0 .. a^14
  2.36742424242424242424e-5, -1.16853632478632478632e-5, 2.88556929181929181929e-6,
  -4.75287771358543417367e-7, 5.87419345784122615908e-8, -5.81053914316701339405e-9,
  4.79152739419287042341e-10, -3.38798497057613627344e-11, 2.09682248163458005129e-12,
  -1.15388708958546722267e-13, 5.71652389994963840563e-15, -2.57527847458882606464e-16,
  1.06374233205628589571e-17, -4.05684533225691464175e-19, 1.43698269270787267713e-20,
  // c^6: a^0 .. a^13
  -1.66933760683760683761e-6, 8.26719576719576719577e-7, -2.04780262799564270153e-7,
  3.38267693164010243474e-8, -4.19196433548240608784e-9, 4.15698868941066373052e-10,
  -3.43609377305997848523e-11, 2.43502464684173453631e-12, -1.51022740324724132031e-13,
  8.32751917296882064349e-15, -4.13345388704315900541e-16, 1.86549816741748347595e-17,
  -7.71899374390607219155e-19, 2.94871803445366483016e-20,
  // c^7: a^0 .. a^12
  1.03339947089947089947e-7, -5.12900472689075630252e-8, 1.27308629348425530056e-8,
  -2.10705144834086981121e-9, 2.6159661206538760478e-10, -2.59867910249436841052e-11,
  2.15159817764179129297e-12, -1.52717277283617470419e-13, 9.4860395766807023421e-15,
  -5.23826671681686974904e-16, 2.60368382177717913307e-17, -1.17665435701530259868e-18,
  4.87496156716962195814e-20,
  // c^8: a^0 .. a^11
  -5.69889414098972922502e-9, 2.83278363733407593057e-9, -7.0414907556589887417e-10,
  1.16702368255163286219e-10, -1.45080190223459827497e-11, 1.44303200464193318461e-12,
  -1.19621568839393117978e-13, 8.5004298022973363789e-15, -5.28594793897300766122e-16,
  2.92208583731488399788e-17, -1.45393297587300581256e-18, 6.57718827075277563723e-20,
  // c^9: a^0 .. a^10
  2.83278363733407593057e-10, -1.40964709572100445116e-10, 3.50765581669707359838e-11,
  -5.81928964102216668642e-12, 7.24136092457324033858e-13, -7.20932752746841370863e-14,
  5.9816492677620678063e-15, -4.2543365078918641397e-16, 2.64777452364433066838e-17,
  -1.46489553554190588605e-18, 7.29462081774903735382e-20,
  // c^10: a^0 .. a^9
  -1.28149735974636768288e-11, 6.38216076395424221511e-12, -1.58933531246804948496e-12,
  2.63875275429255624729e-13, -3.28600869369829636927e-14, 3.27380869255025573955e-15,
  -2.71819315133676549449e-16, 1.93456510810089201168e-17, -1.20480410744022492931e-18,
  6.66988341108665056789e-20,
  // c^11: a^0 .. a^8
  5.31846730329520184593e-13, -2.65036953947544225322e-13, 6.60414237647069437193e-14,
  -1.09712095284799332494e-14, 1.36701264956156059736e-15, -1.36269479107437267912e-16,
  1.13203765281041545304e-17, -8.06108053370228998647e-19, 5.02284842988581267771e-20,
  // c^12: a^0 .. a^7
  -2.03874579959649404094e-14, 1.01646870350252551899e-14, -2.53401856590970911401e-15,
  4.21161534955576394918e-16, -5.25004252615601302131e-17, 5.23576888826891553893e-18,
  -4.35141010474420741179e-19, 3.09988475876031761257e-20,
  // c^13: a^0 .. a^6
  7.26049073930375370705e-16, -3.6213038785936209992e-16, 9.03119440403384047042e-17,
  -1.50156822543289462778e-17, 1.87247848616697836239e-18, -1.86805189542229283727e-19,
  1.55306585636712121772e-20,
  // c^14: a^0 .. a^5
  -2.41420258572908066614e-17, 1.20450537610569185923e-17, -3.00484739600230302241e-18,
  4.99750540031915070093e-19, -6.23381081627418038578e-20, 6.22088238179076307684e-21,
  // c^15: a^0 .. a^4
  7.52815860066057412021e-19, -3.75695036226147969825e-19, 9.37473328160946590052e-20,
  -1.5595443884866448838e-20, 1.94582732474251100926e-21,
  // c^16: a^0 .. a^3
  -2.20997080133028217544e-20, 1.10312828234469547245e-20, -2.7532197370498238685e-21,
  4.58109958087820343719e-22,
  // c^17: a^0 .. a^2
  6.12849045747053040248e-22, -3.05964425992335038863e-22, 7.63770136479907304555e-23,
  // c^18: a^0 .. a^1
  -1.61033908417018441507e-23, 8.04082943512777643151e-24,
  // c^19: a^0 .. a^0
  4.02041471756388821575e-25,
};

// 1 / (n! (2n + 1)), n = 0 .. 19.
constexpr double kDawsonSeries[] = {
  1.0, 3.33333333333333333333e-1, 1.0e-1, 2.38095238095238095238e-2, 4.62962962962962962963e-3,
  7.57575757575757575758e-4, 1.06837606837606837607e-4, 1.32275132275132275132e-5,
  1.45891690009337068161e-6, 1.45038522231504687645e-7, 1.31225329638028050726e-8,
  1.08922210371485733805e-9, 8.35070279514723959168e-11, 5.94779401363763503681e-12,
  3.9554295164585257634e-13, 2.46682701026445692771e-14, 1.4483264643598137265e-15,
  8.03273501241577360914e-17, 4.22140728880708823303e-18, 2.10785519144213582486e-19 };
// exp(-(n h)^2), h = 1/4, n = 1, 3, .., 27.
constexpr double kRybickiWeights[] = {
  9.3941306281347578612e-1, 5.69782824730923009767e-1, 2.09611387151097822524e-1,
  4.67706223839589836528e-2, 6.32971542748574657687e-3, 5.19574682154838481765e-4,
  2.58681002226541212704e-5, 7.81148940830449079547e-7, 1.43072419185676883347e-8,
  1.58939100945163665287e-10, 1.07092323825080764559e-12, 4.37661850287084989382e-15,
  1.08485526404293780251e-17, 1.63101392267018567864e-20 };

// Per-type constants. Real is float or double; float runs the same formulas in float.
template <typename Real>
struct Limits
{
  static_assert(std::is_same<Real, float>::value || std::is_same<Real, double>::value,
    "zooSegmentIntegral: Real must be float or double");
  static constexpr bool IsDouble = std::is_same<Real, double>::value;
  static constexpr Real Eps = std::numeric_limits<Real>::epsilon();
  // Erfcx: exp(x^2) erfc(x) below this, the asymptotic series from it on (the series needs 11
  // terms at x = 12 in double, 7 at x = 6 in float; erfc underflows near 26.5 and 9.2).
  static constexpr Real ErfcxAsymptotic = IsDouble ? Real(12) : Real(6);
  // Above this exp(x^2) (in 2 exp(x^2) - erfcx(-x)) is formed as a product of two halves so that
  // it overflows only when the product does: just below ln(max).
  static constexpr Real ExpSplit =
    Real(0.98 * 0.6931471805599453 * std::numeric_limits<Real>::max_exponent);
};

// Series orders of the thin-segment series by s = a + c: the smallest whose truncation error is
// below eps / 5 of both Front and Back up to each bound (Testing/Python/test_segment_series.py
// measures it at 60 digits and asserts these tables). Above 0.5, where thick cells spend most of
// their time, the tiers are a quarter wide (one order each instead of two to four).
constexpr double kSeriesBound[] = { 1e-6, 1e-4, 1e-3, 1e-2, 0.05, 0.1, 0.25, 0.5, 0.75, 1.0,
  1.25, 1.5, 1.75, 2.0 };
constexpr int kSeriesOrderDouble[] = { 3, 4, 5, 6, 8, 9, 10, 12, 13, 14, 15, 16, 17, 18 };
constexpr int kSeriesOrderFloat[] = { 2, 2, 3, 3, 4, 5, 6, 7, 8, 8, 9, 10, 10, 11 };
constexpr int kSeriesTiers = 14;
// The series is used for a + c <= kSeriesMax, on two pieces up to twice that, the closed forms
// above.
constexpr double kSeriesMax = 2.0;

// exp(x^2) for x >= 0 with the rounding error of x*x put back (x^2 = hi + lo exactly).
template <typename Real>
inline Real ExpSquare(Real x)
{
  const Real hi = x * x;
  const Real lo = std::fma(x, x, -hi);
  if (hi < Limits<Real>::ExpSplit)
  {
    const Real e = std::exp(hi);
    return e + e * lo;
  }
  if (!(hi <= 2 * Limits<Real>::ExpSplit))
  {
    return std::numeric_limits<Real>::infinity(); // far beyond the range (lo may be -inf here)
  }
  const Real t = std::exp(hi / 2); // finite here; the product overflows only if it must
  return t * (t + t * lo);
}

// exp(-x^2) for x >= 0, likewise.
template <typename Real>
inline Real ExpMinusSquare(Real x)
{
  const Real hi = x * x;
  const Real lo = std::fma(x, x, -hi);
  const Real e = std::exp(-hi);
  return e - e * lo;
}

template <typename Real>
Real ErfcxT(Real x)
{
  if (x < 0)
  {
    // erfcx(x) = 2 exp(x^2) - erfcx(-x): the first term is >= 2 and the second <= 1.
    const Real e2 = ExpSquare(-x);
    const Real rest = ErfcxT(-x);
    return (e2 + e2) - rest;
  }
  if (x < Limits<Real>::ErfcxAsymptotic)
  {
    return ExpSquare(x) * std::erfc(x);
  }
  // erfcx(x) ~ 1/(x sqrt(pi)) sum_n (-1)^n (2n-1)!! / (2x^2)^n: alternating, the error is below
  // the first omitted term, which falls below eps/4 long before the terms start to grow.
  const Real r = Real(1) / (2 * x * x);
  Real term = 1;
  Real sum = 1;
  for (int n = 1; n < 40; ++n)
  {
    term *= -Real(2 * n - 1) * r;
    sum += term;
    if (std::fabs(term) < Limits<Real>::Eps / 4)
    {
      break;
    }
  }
  return sum / (x * Real(1.7724538509055160273)); // sqrt(pi)
}

template <typename Real>
Real DawsonT(Real x)
{
  const Real ax = std::fabs(x);
  Real f;
  if (ax < 1)
  {
    // F(x) = exp(-x^2) sum_n x^(2n+1) / (n! (2n+1)): positive terms, no cancellation.
    const Real x2 = ax * ax;
    Real sum = Real(kDawsonSeries[19]);
    for (int n = 18; n >= 0; --n)
    {
      sum = sum * x2 + Real(kDawsonSeries[n]);
    }
    f = ax * sum * ExpMinusSquare(ax);
  }
  else if (ax < 10)
  {
    // Rybicki: F(x) = lim_{h->0} 1/sqrt(pi) sum_{n odd} exp(-(x - n h)^2) / n, with h = 1/4
    // (sampling error ~exp(-(pi/(2h))^2) < 1e-17), summed around n0 = the even integer nearest
    // x/h; terms up to |n| = 27 (the next is below 1e-18 of F). x - n0 h is exact.
    const Real h = Real(0.25);
    const int n0 = 2 * static_cast<int>(std::nearbyint(ax / (2 * h)));
    const Real xp = ax - Real(n0) * h; // in [-h, h]
    const Real q = std::exp(2 * h * xp);
    const Real qinv = 1 / q;
    const Real q2 = q * q;
    const Real qinv2 = qinv * qinv;
    Real up = q;      // q^n
    Real down = qinv; // q^-n
    Real sum = 0;
    for (int i = 0; i < 14; ++i)
    {
      const int n = 2 * i + 1;
      sum += Real(kRybickiWeights[i]) * (up / Real(n0 + n) + down / Real(n0 - n));
      up *= q2;
      down *= qinv2;
    }
    f = sum * std::exp(-xp * xp) * Real(0.56418958354775628695); // 1/sqrt(pi)
  }
  else
  {
    // F(x) ~ 1/(2x) sum_n (2n-1)!! / (2x^2)^n: positive terms whose ratio stays below 1/7 up to
    // the cut, so the tail after the last term is below a sixth of it.
    const Real r = Real(1) / (2 * ax * ax);
    Real term = 1;
    Real sum = 1;
    for (int n = 1; n < 40; ++n)
    {
      term *= Real(2 * n - 1) * r;
      sum += term;
      if (term < Limits<Real>::Eps / 8)
      {
        break;
      }
    }
    f = sum / (2 * ax);
  }
  return x < 0 ? -f : f;
}

// The coefficient of a^k c^m in Front's series (k + m <= kSeriesDegree; kFrontSeries is stored
// by columns of equal m).
constexpr double FrontCoefficient(int k, int m)
{
  return kFrontSeries[m * (kSeriesDegree + 1) - (m * (m - 1)) / 2 + k];
}

// Front's series of a fixed order: the terms of total degree <= Order, Horner in c for all
// powers of a in lockstep (independent, so they pipeline), then Horner in a. Fixed at compile
// time so that it unrolls completely.
template <int Order, typename Real>
ZOO_ALWAYS_INLINE Real SeriesOfOrder(Real a, Real c)
{
  Real pf[Order + 1]; // pf[k]: the coefficient of a^k in Front, a polynomial in c
  ZOO_UNROLL
  for (int k = 0; k <= Order; ++k)
  {
    pf[k] = Real(FrontCoefficient(k, Order - k));
  }
  ZOO_UNROLL
  for (int m = Order - 1; m >= 0; --m)
  {
    ZOO_UNROLL
    for (int k = 0; k < Order - m; ++k)
    {
      pf[k] = pf[k] * c + Real(FrontCoefficient(k, m));
    }
  }
  Real f = pf[Order];
  ZOO_UNROLL
  for (int k = Order - 1; k >= 0; --k)
  {
    f = f * a + pf[k];
  }
  return f;
}

// 1 - exp(-depth) and exp(-depth) for depth >= 0 with one transcendental: below ln 2 the
// opacity from expm1 and the transmittance 1 - opacity (>= 1/2, so the difference is exact to an
// ulp), above it the transmittance from exp and 1 - it (< 1/2, likewise).
template <typename Real>
inline void OpacityOfDepth(Real depth, Real& opacity, Real& transmittance)
{
  if (depth < Real(0.69314718055994530942))
  {
    opacity = -std::expm1(-depth);
    transmittance = 1 - opacity;
  }
  else
  {
    transmittance = std::exp(-depth);
    opacity = 1 - transmittance;
  }
}

// Front and Back of a thin segment (a + c <= kSeriesMax) whose opacity 1 - zeta is `opacity`:
// Front by its power series in a and c, whose coefficients were derived exactly (Front = sum_n
// (-1)^(n+1)/n! int E^n); its leading term (2a + c)/6 is positive and dominates, so the sum keeps
// relative accuracy however thin the segment. The order is the smallest whose truncation error
// is below eps/5 of Front and Back for the a + c at hand (kSeriesBound). Back = opacity - Front
// (Front + Back = 1 - zeta exactly): Back is at least 0.269 of the opacity up to a + c = 2
// (test_segment_series.py), so the difference loses at most a few ulps, and one series is
// evaluated instead of two.
template <typename Real>
inline void SeriesWeights(Real a, Real c, Real opacity, Real& front, Real& back)
{
  const Real s = a + c;
  int tier = 0;
  while (tier < kSeriesTiers - 1 && s > Real(kSeriesBound[tier]))
  {
    ++tier;
  }
  switch (Limits<Real>::IsDouble ? kSeriesOrderDouble[tier] : kSeriesOrderFloat[tier])
  {
    case 2: front = SeriesOfOrder<2>(a, c); break;
    case 3: front = SeriesOfOrder<3>(a, c); break;
    case 4: front = SeriesOfOrder<4>(a, c); break;
    case 5: front = SeriesOfOrder<5>(a, c); break;
    case 6: front = SeriesOfOrder<6>(a, c); break;
    case 7: front = SeriesOfOrder<7>(a, c); break;
    case 8: front = SeriesOfOrder<8>(a, c); break;
    case 9: front = SeriesOfOrder<9>(a, c); break;
    case 10: front = SeriesOfOrder<10>(a, c); break;
    case 11: front = SeriesOfOrder<11>(a, c); break;
    case 12: front = SeriesOfOrder<12>(a, c); break;
    case 13: front = SeriesOfOrder<13>(a, c); break;
    case 14: front = SeriesOfOrder<14>(a, c); break;
    case 15: front = SeriesOfOrder<15>(a, c); break;
    case 16: front = SeriesOfOrder<16>(a, c); break;
    case 17: front = SeriesOfOrder<17>(a, c); break;
    case 18: front = SeriesOfOrder<18>(a, c); break;
    default: front = SeriesOfOrder<kSeriesDegree>(a, c); break;
  }
  back = opacity - front;
}
} // namespace segment_detail

// --- Thin segments by the batch: the software projection's fast path -------------------------
//
// Every segment of a projected cell has a + c <= sMax, a bound the cell gives before its pixels
// are integrated (twice its largest extinction times its diameter). For such segments Front is
// the series of one order N and the opacity the Taylor polynomial of one degree K, both chosen
// once per cell: straight-line code that the compiler unrolls and vectorizes over a row of pixels.
//
// Truncation (Documents/segment-integral.md, "Thin segments by the batch"): for fixed x,
// 1 - exp(-E) and its Taylor polynomial of degree N differ by at most E^(N+1)/(N+1)!, and
// 0 <= E(x) <= E(1) = s/2, so |Front - series| <= (s/2)^N int E / (N+1)! with int E = (2a + c)/6.
// Front >= exp(-s/2) (2a + c)/6 (as 1 - exp(-E) >= E exp(-E)); Back >= 0.269 Opacity for s <= 2
// (test_segment_series.py) and Opacity >= (s/2) exp(-s/2), (2a + c)/6 <= s/3. Relative to Front
// and to Back the truncation is therefore at most 2.48 exp(s/2) (s/2)^N / (N+1)!.
constexpr int kThinMaxOrder = 12;
constexpr double kThinMaxDepth = segment_detail::kSeriesMax; // a + c: the series' own domain
// Degrees of the opacity polynomial, the least taken whose relative truncation at the cell's
// largest depth is below 2^-52.
constexpr int kThinOpacityDegrees[] = { 5, 8, 11, 14, 18 };
constexpr int kThinOpacityDegreeCount = 5;

// The bound above on the relative truncation of Front and Back by the series of `order`, for
// every segment with a + c <= sMax <= kThinMaxDepth.
inline double ThinSeriesRelativeBound(double sMax, int order)
{
  const double half = sMax / 2;
  double bound = 2.48 * std::exp(half);
  for (int k = 1; k <= order; ++k)
  {
    bound *= half / (k + 1);
  }
  return bound;
}

// The least series order <= kThinMaxOrder whose bound is at most relativeTolerance for depths up
// to sMax, or -1 (none, or sMax beyond kThinMaxDepth or not a number).
inline int ThinSeriesOrder(double sMax, double relativeTolerance)
{
  if (!(sMax >= 0 && sMax <= kThinMaxDepth) || !(relativeTolerance > 0))
  {
    return -1;
  }
  for (int order = 1; order <= kThinMaxOrder; ++order)
  {
    if (ThinSeriesRelativeBound(sMax, order) <= relativeTolerance)
    {
      return order;
    }
  }
  return -1;
}

// Index into kThinOpacityDegrees of the least degree K with m^K exp(m) / (K+1)! <= 2^-52 at
// m = sMax / 2 (the relative truncation of 1 - exp(-m), as 1 - exp(-m) >= m exp(-m)); -1 beyond
// kThinMaxDepth.
inline int ThinOpacityDegreeIndex(double sMax)
{
  if (!(sMax >= 0 && sMax <= kThinMaxDepth))
  {
    return -1;
  }
  const double m = sMax / 2;
  for (int i = 0; i < kThinOpacityDegreeCount; ++i)
  {
    const int degree = kThinOpacityDegrees[i];
    double bound = std::exp(m);
    for (int k = 1; k <= degree; ++k)
    {
      bound *= m / k;
    }
    if (bound / (degree + 1) <= std::ldexp(1.0, -52))
    {
      return i;
    }
  }
  return -1;
}

// The largest depth s <= kThinMaxDepth at which the series of `order` still meets
// relativeTolerance (ThinSeriesRelativeBound grows with s), or -1 if it does not even at s = 0;
// found by bisection, to be computed once per tolerance.
inline double ThinSeriesDepthLimit(int order, double relativeTolerance)
{
  if (!(relativeTolerance > 0) || order < 1)
  {
    return -1;
  }
  if (ThinSeriesRelativeBound(kThinMaxDepth, order) <= relativeTolerance)
  {
    return kThinMaxDepth;
  }
  double lo = 0, hi = kThinMaxDepth; // bound(lo) <= tolerance < bound(hi)
  for (int k = 0; k < 60; ++k)
  {
    const double mid = 0.5 * (lo + hi);
    (ThinSeriesRelativeBound(mid, order) <= relativeTolerance ? lo : hi) = mid;
  }
  return lo;
}

// The largest depth s <= kThinMaxDepth at which opacity degree index i is still within 2^-52
// (ThinOpacityDegreeIndex), by bisection.
inline double ThinOpacityDepthLimit(int index)
{
  double lo = 0, hi = kThinMaxDepth;
  if (ThinOpacityDegreeIndex(hi) >= 0 && ThinOpacityDegreeIndex(hi) <= index)
  {
    return hi;
  }
  for (int k = 0; k < 60; ++k)
  {
    const double mid = 0.5 * (lo + hi);
    (ThinOpacityDegreeIndex(mid) <= index ? lo : hi) = mid;
  }
  return lo;
}

// 1 - exp(-m) for 0 <= m <= 1 by its Taylor polynomial of degree K, nested as
// m (1 - m/2 (1 - m/3 (...))): every factor is in [1/2, 1], so it keeps relative accuracy.
template <int K>
ZOO_ALWAYS_INLINE double ThinOpacity(double m)
{
  double p = 1.0;
  ZOO_UNROLL
  for (int k = K; k >= 2; --k)
  {
    p = 1.0 - (m * (1.0 / k)) * p;
  }
  return m * p;
}

// Front, Back and Opacity of a segment with a + c within the bound its cell chose N and K for:
// Front by the series of order N, Opacity by the polynomial of degree K, Back = Opacity - Front.
// Branch-free (a, c >= 0 and finite).
template <int N, int K>
ZOO_ALWAYS_INLINE void ThinSegmentWeights(
  double a, double c, double& front, double& back, double& opacity)
{
  opacity = ThinOpacity<K>((a + c) * 0.5);
  front = segment_detail::SeriesOfOrder<N>(a, c);
  back = opacity - front;
}

// exp(x^2) erfc(x) for all real x, relative error ~1e-15 (see Documents/segment-integral.md);
// +inf only where the value exceeds the double range (x below about -26.6).
inline double Erfcx(double x)
{
  return segment_detail::ErfcxT<double>(x);
}

// Dawson's integral F(x) = exp(-x^2) int_0^x exp(t^2) dt for all real x, relative error ~1e-15.
inline double Dawson(double x)
{
  return segment_detail::DawsonT<double>(x);
}

template <typename Real>
struct SegmentWeights
{
  Real Front;         // weight of the front colour: 1 - Psi
  Real Back;          // weight of the back colour: Psi - zeta
  Real Transmittance; // zeta = exp(-(a + c) / 2)
  Real Opacity;       // 1 - zeta
};

// The weights of one segment with optical depths a = tau_f D (front) and c = tau_b D (back),
// both >= 0 (negative or NaN inputs count as 0; an infinite one makes the segment opaque at its
// front). Real = double is the reference path; Real = float computes the same formulas in float
// (the "float path"). Every branch keeps Front and Back to a relative accuracy (see the document
// for the measured errors), however small they are.
template <typename Real>
SegmentWeights<Real> LinearSegmentWeights(Real a, Real c)
{
  using namespace segment_detail;
  if (!(a > 0))
  {
    a = 0;
  }
  if (!(c > 0))
  {
    c = 0;
  }
  const Real s = a + c;
  SegmentWeights<Real> w;
  if (!(s <= std::numeric_limits<Real>::max()))
  {
    w.Front = 1;
    w.Back = 0;
    w.Transmittance = 0;
    w.Opacity = 1;
    return w;
  }
  // The depth (a + c)/2 = half + halfLo exactly (two-sum): exp(-depth) has a condition number of
  // the depth itself, so the rounding of a + c would cost up to depth * eps (6e-14 at depth 560).
  const Real half = s / 2;
  const Real halfLo = ((a - (s - (s - a))) + (c - (s - a))) / 2;
  Real e, opacity;
  OpacityOfDepth(half, opacity, e);
  w.Transmittance = e - e * halfLo;
  w.Opacity = opacity + e * halfLo;
  if (s <= Real(kSeriesMax))
  {
    SeriesWeights(a, c, w.Opacity, w.Front, w.Back);
    return w;
  }
  if (s <= Real(2 * kSeriesMax))
  {
    // Two thin pieces, split at x0 where the optical depth E(x0) is half the total, so that each
    // piece holds depth s/4 (a + c = s/2 <= kSeriesMax): E(x0) = s/4 gives the stable root
    // x0 = (s/2) / (a + sqrt((a^2 + c^2)/2)), in [0.29, 0.71]. With tau_0 = a (1 - x0) + c x0 the
    // extinction (times D) and C_0 = C_f (1 - x0) + C_b x0 the colour at the split,
    //   Front = F1 + (1 - x0)(B1 + zeta1 F2),  Back = x0 (B1 + zeta1 F2) + zeta1 B2:
    // sums of positive terms at the accuracy of the series.
    const Real x0 = (s / 2) / (a + std::sqrt((a * a + c * c) / 2));
    const Real y0 = 1 - x0;
    const Real tau0 = a * y0 + c * x0;
    Real front1, back1, front2, back2;
    const Real a1 = a * x0, c1 = tau0 * x0, a2 = tau0 * y0, c2 = c * y0;
    Real opacity1, zeta1, opacity2, zeta2; // zeta2 is not needed: zeta = zeta1 zeta2 is known
    OpacityOfDepth((a1 + c1) / 2, opacity1, zeta1);
    OpacityOfDepth((a2 + c2) / 2, opacity2, zeta2);
    SeriesWeights(a1, c1, opacity1, front1, back1);
    SeriesWeights(a2, c2, opacity2, front2, back2);
    const Real middle = back1 + zeta1 * front2; // the weight of C_0
    w.Front = front1 + y0 * middle;
    w.Back = x0 * middle + zeta1 * back2;
    return w;
  }
  // Thick segment (a + c > 4): Psi from a closed form, then Front = 1 - Psi and Back = Psi - zeta
  // (Psi < 0.6 and zeta < 0.14 here: these subtractions lose at most about a factor of 2).
  const Real zeta = w.Transmittance;
  const Real b = c - a; // exact when a and c are within a factor of two of each other
  Real psi;
  if (b == 0)
  {
    psi = -std::expm1(-a) / a;
  }
  else if (b > 0)
  {
    // Psi = sqrt(pi/(2b)) [erfcx(A) - zeta erfcx(C)], A = a/sqrt(2b), C = c/sqrt(2b). Since
    // C^2 - A^2 = (a + c)/2, the bracket is exp(A^2) (erfc(A) - erfc(C)), and as the hazard of
    // erfc exceeds 2t, erfc(C) < zeta erfc(A): no cancellation, also as b -> 0 (A, C -> inf).
    const Real r = std::sqrt(2 * b);
    psi = Real(1.7724538509055160273) / r * (ErfcxT(a / r) - zeta * ErfcxT(c / r));
  }
  else
  {
    // Psi = sqrt(2/|b|) [F(A) - zeta F(C)], A = a/sqrt(2|b|), C = c/sqrt(2|b|): the bracket is
    // exp(-A^2) int_C^A exp(t^2) dt; for a + c > 4 the subtracted part is at most 0.21 of the
    // first (near a + c = 4; it tends to zeta as b -> 0), so no cancellation.
    const Real r = std::sqrt(-2 * b);
    psi = 2 / r * (DawsonT(a / r) - zeta * DawsonT(c / r));
  }
  w.Front = 1 - psi;
  w.Back = psi - zeta;
  return w;
}

// A piecewise-linear transfer function: colour and extinction (per unit length) linear between
// strictly increasing breakpoints Values, constant beyond the ends. All vectors have the size of
// Values; Extinction >= 0 (a negative one counts as 0). An empty function is black and
// transparent.
struct LinearTransferFunction
{
  std::vector<double> Values;
  std::vector<double> Red, Green, Blue, Extinction;

  void Evaluate(double s, double rgb[3], double& extinction) const
  {
    const std::size_t n = this->Values.size();
    if (n == 0)
    {
      rgb[0] = rgb[1] = rgb[2] = extinction = 0;
      return;
    }
    // The first breakpoint above s; beyond the ends the end values (NaN takes the last).
    const std::size_t i =
      std::upper_bound(this->Values.begin(), this->Values.end(), s) - this->Values.begin();
    if (i == 0 || i == n)
    {
      this->At(i == n ? n - 1 : 0, rgb, extinction);
      return;
    }
    const double t = (s - this->Values[i - 1]) / (this->Values[i] - this->Values[i - 1]);
    auto mix = [t, i](const std::vector<double>& v) { return v[i - 1] + t * (v[i] - v[i - 1]); };
    rgb[0] = mix(this->Red);
    rgb[1] = mix(this->Green);
    rgb[2] = mix(this->Blue);
    extinction = mix(this->Extinction);
  }

  // The values at breakpoint i.
  void At(std::size_t i, double rgb[3], double& extinction) const
  {
    rgb[0] = this->Red[i];
    rgb[1] = this->Green[i];
    rgb[2] = this->Blue[i];
    extinction = this->Extinction[i];
  }
};

// The transfer function over one cell's scalar range [lo, hi]. Where no breakpoint lies strictly
// inside the range (the common case in a fine mesh), colour and extinction are affine in the
// scalar there: value = value at Base + (s - Base) slope, Base the piece's first breakpoint (the
// difference first, so that a range far from 0 keeps its digits). Otherwise Linear is false and
// the segments must be split at the breakpoints (IntegrateLinearSegment).
struct CellTransfer
{
  bool Linear = false;
  double Base = 0.0;
  double Rgb[3] = { 0.0, 0.0, 0.0 };
  double RgbSlope[3] = { 0.0, 0.0, 0.0 };
  double Extinction = 0.0;
  double ExtinctionSlope = 0.0;
  double ExtinctionMax = 0.0; // the largest extinction over [lo, hi] (Linear only)

  void Evaluate(double s, double rgb[3], double& extinction) const
  {
    const double d = s - this->Base;
    for (int k = 0; k < 3; ++k)
    {
      rgb[k] = this->Rgb[k] + d * this->RgbSlope[k];
    }
    extinction = std::max(0.0, this->Extinction + d * this->ExtinctionSlope);
  }
};

// The piece of `tf` over [lo, hi] (lo <= hi): affine where no breakpoint lies strictly inside,
// constant beyond the ends (as LinearTransferFunction::Evaluate).
inline CellTransfer TransferOver(const LinearTransferFunction& tf, double lo, double hi)
{
  CellTransfer t;
  const std::vector<double>& v = tf.Values;
  const std::size_t n = v.size();
  t.Base = lo;
  if (n == 0)
  {
    t.Linear = true; // black and transparent
    return t;
  }
  // The first breakpoint above lo; one below hi lies strictly inside.
  const std::size_t i = std::upper_bound(v.begin(), v.end(), lo) - v.begin();
  if (i < n && v[i] < hi)
  {
    return t;
  }
  t.Linear = true;
  if (i == 0 || i == n)
  {
    // Beyond an end: constant.
    tf.At(i == 0 ? 0 : n - 1, t.Rgb, t.Extinction);
  }
  else
  {
    double rgb[3], tau;
    tf.At(i - 1, t.Rgb, t.Extinction);
    tf.At(i, rgb, tau);
    const double span = v[i] - v[i - 1];
    t.Base = v[i - 1];
    for (int k = 0; k < 3; ++k)
    {
      t.RgbSlope[k] = (rgb[k] - t.Rgb[k]) / span;
    }
    t.ExtinctionSlope = (tau - t.Extinction) / span;
  }
  double tauLo, tauHi, rgb[3];
  t.Evaluate(lo, rgb, tauLo);
  t.Evaluate(hi, rgb, tauHi);
  t.ExtinctionMax = std::max(tauLo, tauHi);
  return t;
}


// A cell's scalar range [lo, hi] cut at the transfer function's nodes strictly inside it: Count
// pieces (at most kMaxCellPieces), piece k over [Lower[k], Lower[k + 1]], each affine
// (CellTransfer). The first piece reaches down to -inf and the last up to +inf, so that a scalar
// a rounding outside the range falls in the end piece.
constexpr int kMaxCellPieces = 8;
struct CellPieces
{
  int Count = 0;
  double Lower[kMaxCellPieces + 1];
  CellTransfer Piece[kMaxCellPieces];
};

// The pieces of `tf` over [lo, hi]; false (and Count 0) when more than kMaxCellPieces.
inline bool PiecesOver(const LinearTransferFunction& tf, double lo, double hi, CellPieces& pieces)
{
  pieces.Count = 0;
  const std::vector<double>& v = tf.Values;
  std::size_t i = std::upper_bound(v.begin(), v.end(), lo) - v.begin();
  double from = lo;
  while (true)
  {
    const bool last = !(i < v.size() && v[i] < hi);
    const double to = last ? hi : v[i];
    if (pieces.Count == kMaxCellPieces)
    {
      pieces.Count = 0;
      return false;
    }
    pieces.Lower[pieces.Count] = pieces.Count == 0 ? -std::numeric_limits<double>::max() : from;
    pieces.Piece[pieces.Count] = TransferOver(tf, from, to);
    ++pieces.Count;
    if (last)
    {
      break;
    }
    from = to;
    ++i;
  }
  pieces.Lower[pieces.Count] = std::numeric_limits<double>::max();
  return true;
}

// The emission-absorption integral over one ray segment of `length` along which the scalar goes
// linearly from sFront (the end nearest the eye) to sBack: the segment is split at every
// breakpoint strictly between the two (found by binary search: O(log n + pieces)), each piece is
// integrated exactly with LinearSegmentWeights<double> and the pieces are composited front to
// back. rgba[0..2] is the premultiplied colour, rgba[3] = 1 - transmittance (formed from the
// total optical depth, so it keeps its relative accuracy when small). length <= 0 gives zeros.
inline void IntegrateLinearSegment(
  const LinearTransferFunction& tf, double sFront, double sBack, double length, double rgba[4])
{
  rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0;
  if (!(length > 0) || tf.Values.empty())
  {
    return;
  }
  double rgbFront[3], tauFront, rgbBack[3], tauBack;
  tf.Evaluate(sFront, rgbFront, tauFront);
  double depth = 0;         // optical depth in front of the current piece
  double transmittance = 1; // exp(-depth)
  // Adds the piece from the current front (rgbFront, tauFront) to (rgbBack, tauBack).
  auto piece = [&](double pieceLength) {
    const SegmentWeights<double> w =
      LinearSegmentWeights<double>(tauFront * pieceLength, tauBack * pieceLength);
    for (int k = 0; k < 3; ++k)
    {
      rgba[k] += transmittance * (rgbFront[k] * w.Front + rgbBack[k] * w.Back);
    }
    depth += (std::max(tauFront, 0.0) + std::max(tauBack, 0.0)) * pieceLength / 2;
    transmittance *= w.Transmittance;
    for (int k = 0; k < 3; ++k)
    {
      rgbFront[k] = rgbBack[k];
    }
    tauFront = tauBack;
  };
  const std::vector<double>& v = tf.Values;
  if (sFront != sBack && sFront == sFront && sBack == sBack)
  {
    const double span = sBack - sFront; // the scalar change over the whole segment
    double at = sFront;                 // the scalar at the current piece's front
    if (sFront < sBack)
    {
      // Breakpoints in (sFront, sBack), ascending.
      for (std::size_t i = std::upper_bound(v.begin(), v.end(), sFront) - v.begin();
           i < v.size() && v[i] < sBack; ++i)
      {
        tf.At(i, rgbBack, tauBack);
        piece((v[i] - at) / span * length);
        at = v[i];
      }
    }
    else
    {
      // Breakpoints in (sBack, sFront), descending.
      for (std::size_t i = std::lower_bound(v.begin(), v.end(), sFront) - v.begin();
           i > 0 && v[i - 1] > sBack; --i)
      {
        tf.At(i - 1, rgbBack, tauBack);
        piece((v[i - 1] - at) / span * length);
        at = v[i - 1];
      }
    }
    tf.Evaluate(sBack, rgbBack, tauBack);
    piece((sBack - at) / span * length);
  }
  else
  {
    tf.Evaluate(sBack, rgbBack, tauBack);
    piece(length);
  }
  rgba[3] = -std::expm1(-depth);
}
} // namespace zoo

#endif
