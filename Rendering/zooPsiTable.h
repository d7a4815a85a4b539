// The table from which the hardware projection's fragments take the segment integral's Psi
// (zooSegmentIntegral.h: Psi = int_0^1 exp(-a x - (c - a) x^2 / 2) dx, a and c the optical
// depths of the extinction at the two ends), sampled from zoo::LinearSegmentWeights, the one
// integrator, so that a fragment can weigh the front and back colours of every piece of its
// segment (Front = 1 - Psi, Back = Psi - exp(-(a + c) / 2)).
//
// Why these coordinates: p = 1 / sqrt(1 + a) and q = 1 / sqrt(1 + c) map [0, inf)^2 onto
// (0, 1]^2, and Psi is smooth in them, also where it is not in a and c (Psi ~ 1 / a for large a,
// ~ sqrt(pi / (2 c)) for large c and small a: both linear in p or q near 0); it is 0 on the
// edges p = 0 and q = 0. Bilinear interpolation of PsiTableSize^2 samples then stays within about
// 7e-5 of Psi everywhere (TestZooSegmentIntegral measures it); thin pieces (a + c < 0.02) use the
// series instead, and lose nothing to the table.
#ifndef zooPsiTable_h
#define zooPsiTable_h

#include "zooSegmentIntegral.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace zoo
{
constexpr int PsiTableSize = 512;

/// Psi at the table's sample (i, j): p = i / (n - 1), q = j / (n - 1).
inline double PsiTableSample(int i, int j, int n)
{
  const double p = static_cast<double>(i) / (n - 1);
  const double q = static_cast<double>(j) / (n - 1);
  if (p <= 0 || q <= 0)
  {
    return 0; // an end of infinite extinction: nothing seen behind it
  }
  const double a = 1 / (p * p) - 1;
  const double c = 1 / (q * q) - 1;
  return 1 - LinearSegmentWeights<double>(a, c).Front;
}

/// The n x n table, row j (q) after row j - 1, as floats for a texture.
inline std::vector<float> BuildPsiTable(int n = PsiTableSize)
{
  std::vector<float> table(static_cast<std::size_t>(n) * n);
  for (int j = 0; j < n; ++j)
  {
    for (int i = 0; i < n; ++i)
    {
      table[static_cast<std::size_t>(j) * n + i] = static_cast<float>(PsiTableSample(i, j, n));
    }
  }
  return table;
}

/// What a fragment reads from the table for optical depths a, c >= 0 (bilinear, as the shader
/// does it by hand; in double here): for tests that state the table's error.
inline double PsiFromTable(const std::vector<float>& table, int n, double a, double c)
{
  const double x = (n - 1) / std::sqrt(1 + a);
  const double y = (n - 1) / std::sqrt(1 + c);
  const int i = std::min(static_cast<int>(x), n - 2);
  const int j = std::min(static_cast<int>(y), n - 2);
  const double s = x - i, t = y - j;
  auto at = [&](int di, int dj) { return double(table[static_cast<std::size_t>(j + dj) * n + i + di]); };
  return (1 - t) * ((1 - s) * at(0, 0) + s * at(1, 0)) + t * ((1 - s) * at(0, 1) + s * at(1, 1));
}
}

#endif
