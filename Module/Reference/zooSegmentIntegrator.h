// Emission-absorption along one ray segment inside one cell, for zoo-reference: the scalar s(t)
// is any smooth function (trilinear in a hexahedron, so not linear along the ray), the transfer
// function piecewise linear in s. The segment is split where s crosses a breakpoint, and each
// piece is integrated by composite Gauss-Legendre collocation, doubling the panels until two
// resolutions agree to the tolerance.
#ifndef zooSegmentIntegrator_h
#define zooSegmentIntegrator_h

#include <vector>

namespace zoo
{
// A piecewise-linear transfer function in data values: colour and extinction (opacity / unit
// distance) given at increasing breakpoints, linear between them and constant beyond the ends.
struct TransferFunction
{
  std::vector<double> Values;     // breakpoints, strictly increasing
  std::vector<double> Red, Green, Blue;
  std::vector<double> Extinction; // per unit length

  // Colour and extinction at data value s.
  void Evaluate(double s, double rgb[3], double& extinction) const;
};

// The scalar along a ray, as a function of the ray parameter.
class ScalarAlongRay
{
public:
  virtual ~ScalarAlongRay() = default;
  virtual double operator()(double t) = 0;
};

// What a segment adds to a ray: premultiplied colour as seen from its front, its optical depth,
// and the estimate of the error of those (maximum over colour channels and opacity).
struct SegmentResult
{
  double Color[3] = { 0, 0, 0 };
  double OpticalDepth = 0.0;
  double ErrorEstimate = 0.0;
  int Evaluations = 0;
  bool Converged = true;
};

class SegmentIntegrator
{
public:
  explicit SegmentIntegrator(const TransferFunction& tf);

  // Integrates over [t0, t1]. With `linear` s is taken to be linear between s(t0) and s(t1) (the
  // breakpoint crossings are then found exactly). The result is accurate to `tolerance` in each
  // channel (estimated by comparing n and 2n panels).
  SegmentResult Integrate(
    ScalarAlongRay& s, double t0, double t1, bool linear, double tolerance) const;

  // The parameters where s crosses a breakpoint in (t0, t1), sorted. A non-linear s is sampled at
  // `samples` + 1 points and each sign change bisected to rounding.
  void FindCrossings(ScalarAlongRay& s, double t0, double t1, bool linear,
    std::vector<double>& crossings) const;

  // Dense samples per segment used to find the crossings of a non-linear s.
  static constexpr int CrossingSamples = 16;
  // Gauss-Legendre points per panel.
  static constexpr int Order = 8;
  // Panels per piece are doubled up to this many before giving up (then Converged is false).
  static constexpr int MaxPanels = 4096;

private:
  // Colour and optical depth of a piece with `panels` panels.
  void IntegratePiece(ScalarAlongRay& s, double a, double b, int panels, double color[3],
    double& depth, int& evaluations) const;

  const TransferFunction& TF;
  double Nodes[Order];            // Gauss-Legendre nodes on [0, 1]
  double Weights[Order];          // and weights
  double Partial[Order][Order];   // integral over [0, Nodes[i]] of the j-th Lagrange polynomial
};
}

#endif
