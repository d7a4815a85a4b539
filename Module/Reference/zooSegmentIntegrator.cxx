#include "zooSegmentIntegrator.h"

#include <algorithm>
#include <cmath>

namespace zoo
{
//------------------------------------------------------------------------------
void TransferFunction::Evaluate(double s, double rgb[3], double& extinction) const
{
  const std::size_t n = this->Values.size();
  std::size_t lo = 0;
  std::size_t hi = 0;
  double f = 0.0;
  if (n == 0)
  {
    rgb[0] = rgb[1] = rgb[2] = 0.0;
    extinction = 0.0;
    return;
  }
  if (s <= this->Values.front())
  {
    lo = hi = 0;
  }
  else if (s >= this->Values.back())
  {
    lo = hi = n - 1;
  }
  else
  {
    hi = static_cast<std::size_t>(
      std::upper_bound(this->Values.begin(), this->Values.end(), s) - this->Values.begin());
    lo = hi - 1;
    f = (s - this->Values[lo]) / (this->Values[hi] - this->Values[lo]);
  }
  rgb[0] = this->Red[lo] + f * (this->Red[hi] - this->Red[lo]);
  rgb[1] = this->Green[lo] + f * (this->Green[hi] - this->Green[lo]);
  rgb[2] = this->Blue[lo] + f * (this->Blue[hi] - this->Blue[lo]);
  extinction = this->Extinction[lo] + f * (this->Extinction[hi] - this->Extinction[lo]);
}

//------------------------------------------------------------------------------
SegmentIntegrator::SegmentIntegrator(const TransferFunction& tf)
  : TF(tf)
{
  // Gauss-Legendre on [-1, 1] by Newton's method on the Legendre polynomial, then on [0, 1].
  const int n = Order;
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < n; ++i)
  {
    double x = std::cos(pi * (i + 0.75) / (n + 0.5));
    double derivative = 1.0;
    for (int iteration = 0; iteration < 100; ++iteration)
    {
      double p0 = 1.0;
      double p1 = x;
      for (int k = 2; k <= n; ++k)
      {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      derivative = n * (x * p1 - p0) / (x * x - 1.0);
      const double step = p1 / derivative;
      x -= step;
      if (std::abs(step) < 1e-16)
      {
        break;
      }
    }
    this->Nodes[n - 1 - i] = 0.5 * (x + 1.0);
    this->Weights[n - 1 - i] = 1.0 / ((1.0 - x * x) * derivative * derivative);
  }
  // Partial[i][j] = integral over [0, Nodes[i]] of the Lagrange polynomial of node j (degree
  // n - 1, so the n-point rule on [0, Nodes[i]] is exact).
  for (int i = 0; i < n; ++i)
  {
    for (int j = 0; j < n; ++j)
    {
      double sum = 0.0;
      for (int q = 0; q < n; ++q)
      {
        const double y = this->Nodes[i] * this->Nodes[q];
        double l = 1.0;
        for (int m = 0; m < n; ++m)
        {
          if (m != j)
          {
            l *= (y - this->Nodes[m]) / (this->Nodes[j] - this->Nodes[m]);
          }
        }
        sum += this->Weights[q] * l;
      }
      this->Partial[i][j] = this->Nodes[i] * sum;
    }
  }
}

//------------------------------------------------------------------------------
void SegmentIntegrator::FindCrossings(ScalarAlongRay& s, double t0, double t1, bool linear,
  std::vector<double>& crossings) const
{
  crossings.clear();
  const std::vector<double>& b = this->TF.Values;
  if (b.empty() || !(t1 > t0))
  {
    return;
  }
  if (linear)
  {
    const double s0 = s(t0);
    const double s1 = s(t1);
    if (s0 == s1)
    {
      return;
    }
    for (double value : b)
    {
      if ((value - s0) * (value - s1) < 0.0)
      {
        crossings.push_back(t0 + (value - s0) / (s1 - s0) * (t1 - t0));
      }
    }
  }
  else
  {
    double values[CrossingSamples + 1];
    double params[CrossingSamples + 1];
    for (int i = 0; i <= CrossingSamples; ++i)
    {
      params[i] = i == CrossingSamples ? t1 : t0 + (t1 - t0) * i / CrossingSamples;
      values[i] = s(params[i]);
    }
    for (int i = 0; i < CrossingSamples; ++i)
    {
      for (double value : b)
      {
        const double fa = values[i] - value;
        const double fb = values[i + 1] - value;
        if (fa == 0.0 && i > 0)
        {
          crossings.push_back(params[i]);
          continue;
        }
        if (!(fa * fb < 0.0))
        {
          continue;
        }
        double lo = params[i];
        double hi = params[i + 1];
        double flo = fa;
        for (int iteration = 0; iteration < 80 && hi - lo > 1e-15 * (t1 - t0); ++iteration)
        {
          const double mid = 0.5 * (lo + hi);
          const double fm = s(mid) - value;
          if (fm == 0.0)
          {
            lo = hi = mid;
            break;
          }
          if ((fm < 0.0) == (flo < 0.0))
          {
            lo = mid;
            flo = fm;
          }
          else
          {
            hi = mid;
          }
        }
        crossings.push_back(0.5 * (lo + hi));
      }
    }
  }
  std::sort(crossings.begin(), crossings.end());
  crossings.erase(std::unique(crossings.begin(), crossings.end()), crossings.end());
}

//------------------------------------------------------------------------------
void SegmentIntegrator::IntegratePiece(ScalarAlongRay& s, double a, double b, int panels,
  double color[3], double& depth, int& evaluations) const
{
  const double h = (b - a) / panels;
  color[0] = color[1] = color[2] = 0.0;
  depth = 0.0;
  double kappa[Order];
  double rgb[Order][3];
  for (int p = 0; p < panels; ++p)
  {
    const double start = a + p * h;
    for (int j = 0; j < Order; ++j)
    {
      this->TF.Evaluate(s(start + h * this->Nodes[j]), rgb[j], kappa[j]);
    }
    evaluations += Order;
    double panelDepth = 0.0;
    for (int j = 0; j < Order; ++j)
    {
      // Optical depth at the node, from the collocation polynomial through the nodes' extinction.
      double tau = 0.0;
      for (int k = 0; k < Order; ++k)
      {
        tau += this->Partial[j][k] * kappa[k];
      }
      const double weight = h * this->Weights[j] * kappa[j] * std::exp(-(depth + h * tau));
      for (int c = 0; c < 3; ++c)
      {
        color[c] += weight * rgb[j][c];
      }
      panelDepth += this->Weights[j] * kappa[j];
    }
    depth += h * panelDepth;
  }
}

//------------------------------------------------------------------------------
SegmentResult SegmentIntegrator::Integrate(
  ScalarAlongRay& s, double t0, double t1, bool linear, double tolerance) const
{
  SegmentResult result;
  if (!(t1 > t0))
  {
    return result;
  }
  std::vector<double> cuts;
  this->FindCrossings(s, t0, t1, linear, cuts);
  result.Evaluations += linear ? 2 : CrossingSamples + 1;
  cuts.insert(cuts.begin(), t0);
  cuts.push_back(t1);
  const int pieces = static_cast<int>(cuts.size()) - 1;
  const double pieceTolerance = tolerance / pieces;
  double transmittance = 1.0;
  for (int piece = 0; piece < pieces; ++piece)
  {
    const double a = cuts[piece];
    const double b = cuts[piece + 1];
    if (!(b > a))
    {
      continue;
    }
    int panels = 1;
    double coarse[3], fine[3], coarseDepth, fineDepth;
    this->IntegratePiece(s, a, b, panels, coarse, coarseDepth, result.Evaluations);
    double error = 0.0;
    for (;;)
    {
      this->IntegratePiece(s, a, b, 2 * panels, fine, fineDepth, result.Evaluations);
      error = std::abs(std::exp(-fineDepth) - std::exp(-coarseDepth));
      for (int c = 0; c < 3; ++c)
      {
        error = std::max(error, std::abs(fine[c] - coarse[c]));
      }
      panels *= 2;
      if (error <= pieceTolerance || !std::isfinite(error))
      {
        break;
      }
      if (panels >= MaxPanels)
      {
        result.Converged = false;
        break;
      }
      std::copy(fine, fine + 3, coarse);
      coarseDepth = fineDepth;
    }
    for (int c = 0; c < 3; ++c)
    {
      result.Color[c] += transmittance * fine[c];
    }
    result.ErrorEstimate += transmittance * error;
    result.OpticalDepth += fineDepth;
    transmittance = std::exp(-result.OpticalDepth);
  }
  return result;
}
}
