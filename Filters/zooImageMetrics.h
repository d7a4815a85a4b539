/**
 * @file zooImageMetrics.h
 * @brief The numeric core of vtkZooImageComparison, free of VTK so it can be tested alone.
 *
 * Both images are interleaved premultiplied RGBA floats (4 values a pixel) of the same size.
 * A pixel where either image has a NaN in any channel is a NaN pixel: it is counted in NaNPixels
 * and left out of RMSE, MaxAbsError, PSNR and PixelsOff (a NaN would otherwise poison them all).
 * Equal values (including equal infinities) differ by 0; an infinity against anything else
 * differs by +inf. PSNR has peak 1.0 and is +inf when the MSE is 0.
 *
 * Private header of ZooVolume::Filters (not installed).
 *
 * @sa vtkZooImageComparison
 */
#ifndef zooImageMetrics_h
#define zooImageMetrics_h

#include <cmath>   // For std::isnan, std::sqrt, std::log10
#include <cstddef> // For std::size_t
#include <limits>  // For std::numeric_limits

namespace zoo
{

struct ImageMetrics
{
  double RMSE = 0.0;
  double MaxAbsError = 0.0;
  double PSNR = std::numeric_limits<double>::infinity();
  std::size_t PixelsOff = 0;
  std::size_t NumberOfPixels = 0;
  std::size_t NaNPixels = 0;
  // Index of the first pixel reaching MaxAbsError; -1 when every pixel is a NaN pixel.
  long long MaxErrorIndex = -1;
};

/**
 * Compares @p numberOfPixels RGBA pixels of @p test against @p reference. A pixel is "off" when
 * any channel differs by more than @p threshold (strictly). When @p diff is not null it receives
 * the per-channel absolute differences (NaN where a channel of either image is NaN).
 */
inline ImageMetrics ComputeImageMetrics(const float* test, const float* reference,
  std::size_t numberOfPixels, double threshold, float* diff = nullptr)
{
  ImageMetrics m;
  m.NumberOfPixels = numberOfPixels;
  double sumSquares = 0.0;
  std::size_t counted = 0;
  for (std::size_t p = 0; p < numberOfPixels; ++p)
  {
    const float* a = test + 4 * p;
    const float* b = reference + 4 * p;
    bool nanPixel = false;
    double pixelMax = 0.0;
    double pixelSquares = 0.0;
    for (int c = 0; c < 4; ++c)
    {
      double d = 0.0;
      if (std::isnan(a[c]) || std::isnan(b[c]))
      {
        nanPixel = true;
        d = std::numeric_limits<double>::quiet_NaN();
      }
      else if (a[c] != b[c])
      {
        // Doubles keep float differences exact and make inf - (-inf) = inf, never NaN.
        d = std::fabs(static_cast<double>(a[c]) - static_cast<double>(b[c]));
      }
      if (diff)
      {
        diff[4 * p + c] = static_cast<float>(d);
      }
      if (!std::isnan(d))
      {
        pixelSquares += d * d;
        pixelMax = d > pixelMax ? d : pixelMax;
      }
    }
    if (nanPixel)
    {
      ++m.NaNPixels;
      continue;
    }
    ++counted;
    sumSquares += pixelSquares;
    if (pixelMax > threshold)
    {
      ++m.PixelsOff;
    }
    if (m.MaxErrorIndex < 0 || pixelMax > m.MaxAbsError)
    {
      m.MaxAbsError = pixelMax;
      m.MaxErrorIndex = static_cast<long long>(p);
    }
  }
  const double mse = counted ? sumSquares / (4.0 * static_cast<double>(counted)) : 0.0;
  m.RMSE = std::sqrt(mse);
  m.PSNR = mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
  return m;
}

} // namespace zoo

#endif
// VTK-HeaderTest-Exclude: zooImageMetrics.h
