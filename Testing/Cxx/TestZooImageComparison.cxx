// vtkZooImageComparison and its numeric core zoo::ComputeImageMetrics against metrics worked out
// by hand on tiny images: RMSE, max error and its pixel, PSNR, pixels off on both sides of the
// threshold, identical images, a size mismatch, NaN pixels and unsigned char against float input.

#include "vtkCommand.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkZooImageComparison.h"

#include "zooImageMetrics.h"

#include "zooTestSupport.h"

#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace
{
bool Near(double a, double b)
{
  return std::fabs(a - b) <= 1e-12 * std::max(1.0, std::fabs(b));
}

using ErrorObserver = zootest::MessageCounter;

vtkSmartPointer<vtkImageData> FloatImage(int w, int h, int nc, const std::vector<float>& values)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(w, h, 1);
  vtkNew<vtkFloatArray> scalars;
  scalars->SetNumberOfComponents(nc);
  scalars->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    scalars->SetValue(static_cast<vtkIdType>(i), values[i]);
  }
  image->GetPointData()->SetScalars(scalars);
  return image;
}

void TestCore()
{
  // Two pixels; pixel 1 is off by 0.25 in R: MSE = 0.25^2 / 8, PSNR = 10 log10(128).
  const float a[8] = { 0.5f, 0.5f, 0.5f, 1.0f, 0.75f, 0.5f, 0.5f, 1.0f };
  const float b[8] = { 0.5f, 0.5f, 0.5f, 1.0f, 0.5f, 0.5f, 0.5f, 1.0f };
  float diff[8];
  zoo::ImageMetrics m = zoo::ComputeImageMetrics(a, b, 2, 0.25, diff);
  ZOO_CHECK(Near(m.RMSE, std::sqrt(0.0625 / 8.0)));
  ZOO_CHECK(m.MaxAbsError == 0.25);
  ZOO_CHECK(Near(m.PSNR, 10.0 * std::log10(128.0)));
  ZOO_CHECK(m.PixelsOff == 0); // 0.25 is not more than the threshold 0.25
  ZOO_CHECK(m.NumberOfPixels == 2 && m.NaNPixels == 0 && m.MaxErrorIndex == 1);
  ZOO_CHECK(diff[4] == 0.25f && diff[0] == 0.0f && diff[7] == 0.0f);
  m = zoo::ComputeImageMetrics(a, b, 2, 0.2499);
  ZOO_CHECK(m.PixelsOff == 1);

  // Identical: RMSE 0, PSNR +inf, max at the first pixel.
  m = zoo::ComputeImageMetrics(a, a, 2, 0.0);
  ZOO_CHECK(m.RMSE == 0.0 && m.MaxAbsError == 0.0 && m.PixelsOff == 0);
  ZOO_CHECK(std::isinf(m.PSNR) && m.PSNR > 0);
  ZOO_CHECK(m.MaxErrorIndex == 0);

  // Equal infinities differ by 0; inf against a number by inf.
  const float inf = std::numeric_limits<float>::infinity();
  const float c[4] = { inf, -inf, 0.0f, 1.0f };
  const float d[4] = { inf, -inf, 0.0f, inf };
  m = zoo::ComputeImageMetrics(c, c, 1, 0.0);
  ZOO_CHECK(m.RMSE == 0.0 && m.NaNPixels == 0);
  m = zoo::ComputeImageMetrics(c, d, 1, 0.0);
  ZOO_CHECK(std::isinf(m.MaxAbsError) && std::isinf(m.RMSE) && m.PixelsOff == 1);

  // All NaN: nothing to measure.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float e[4] = { nan, 0.0f, 0.0f, 1.0f };
  m = zoo::ComputeImageMetrics(e, b, 1, 0.0);
  ZOO_CHECK(m.NaNPixels == 1 && m.RMSE == 0.0 && m.MaxErrorIndex == -1);
}

void TestAlgorithm()
{
  // 2x2 RGBA; pixel (1, 1) (index 3) differs by 0.5 in G, pixel (1, 0) by 0.1 in A.
  std::vector<float> ref(16, 0.25f);
  std::vector<float> test = ref;
  test[4 * 3 + 1] = 0.75f;
  test[4 * 1 + 3] = 0.25f + 0.1f;
  const double small = static_cast<double>(0.25f + 0.1f) - 0.25;
  vtkNew<vtkZooImageComparison> comparison;
  comparison->SetTestData(FloatImage(2, 2, 4, test));
  comparison->SetReferenceData(FloatImage(2, 2, 4, ref));
  ZOO_CHECK(Near(comparison->GetThreshold(), 1.0 / 255.0));
  comparison->Update();
  const double mse = (0.25 + small * small) / 16.0;
  ZOO_CHECK(comparison->GetValid());
  ZOO_CHECK(Near(comparison->GetRMSE(), std::sqrt(mse)));
  ZOO_CHECK(comparison->GetMaxAbsError() == 0.5);
  ZOO_CHECK(Near(comparison->GetPSNR(), -10.0 * std::log10(mse)));
  ZOO_CHECK(comparison->GetPixelsOff() == 2);
  ZOO_CHECK(comparison->GetNumberOfPixels() == 4);
  ZOO_CHECK(comparison->GetNaNPixels() == 0);
  int at[2] = { -1, -1 };
  comparison->GetMaxErrorPixel(at);
  ZOO_CHECK(at[0] == 1 && at[1] == 1);

  // The difference image.
  vtkImageData* diff = comparison->GetOutput();
  auto* diffArray = vtkFloatArray::SafeDownCast(diff->GetPointData()->GetScalars());
  ZOO_CHECK(diffArray && diffArray->GetNumberOfComponents() == 4);
  ZOO_CHECK(diffArray && diffArray->GetNumberOfTuples() == 4);
  if (diffArray && diffArray->GetNumberOfTuples() == 4)
  {
    ZOO_CHECK(diffArray->GetValue(4 * 3 + 1) == 0.5f);
    ZOO_CHECK(diffArray->GetValue(0) == 0.0f);
  }

  // Threshold on both sides of the 0.1 error: 0.5 is always off.
  comparison->SetThreshold(small);
  comparison->Update();
  ZOO_CHECK(comparison->GetPixelsOff() == 1);
  comparison->SetThreshold(small * 0.999);
  comparison->Update();
  ZOO_CHECK(comparison->GetPixelsOff() == 2);
  comparison->SetThreshold(0.5);
  comparison->Update();
  ZOO_CHECK(comparison->GetPixelsOff() == 0);

  // Identical images.
  comparison->SetTestData(FloatImage(2, 2, 4, ref));
  comparison->Update();
  ZOO_CHECK(comparison->GetValid() && comparison->GetRMSE() == 0.0);
  ZOO_CHECK(std::isinf(comparison->GetPSNR()) && comparison->GetPSNR() > 0);
  ZOO_CHECK(comparison->GetPixelsOff() == 0 && comparison->GetMaxAbsError() == 0.0);

  // RGB against RGBA with A = 1 is identical.
  vtkNew<vtkZooImageComparison> rgb;
  rgb->SetTestData(FloatImage(1, 2, 3, { 0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f }));
  rgb->SetReferenceData(FloatImage(1, 2, 4, { 0.1f, 0.2f, 0.3f, 1.0f, 0.4f, 0.5f, 0.6f, 1.0f }));
  rgb->Update();
  ZOO_CHECK(rgb->GetValid() && rgb->GetRMSE() == 0.0);
}

void TestSizeMismatch()
{
  vtkNew<ErrorObserver> errors;
  vtkNew<vtkZooImageComparison> comparison;
  comparison->AddObserver(vtkCommand::ErrorEvent, errors);
  comparison->SetTestData(FloatImage(3, 2, 4, std::vector<float>(24, 0.0f)));
  comparison->SetReferenceData(FloatImage(2, 2, 4, std::vector<float>(16, 0.0f)));
  comparison->Update();
  ZOO_CHECK(errors->Errors == 1);
  ZOO_CHECK(errors->Last.find("3x2") != std::string::npos);
  ZOO_CHECK(errors->Last.find("2x2") != std::string::npos);
  ZOO_CHECK(!comparison->GetValid());
  ZOO_CHECK(comparison->GetNumberOfPixels() == 0);
  ZOO_CHECK(comparison->GetOutput()->GetNumberOfPoints() == 0);
}

void TestNaN()
{
  // Pixel 0 has a NaN in the test, pixel 2 in the reference; pixel 1 is off by 0.5 in R.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> ref(12, 0.0f);
  std::vector<float> test(12, 0.0f);
  test[0 + 2] = nan;
  ref[8 + 3] = nan;
  test[4] = 0.5f;
  vtkNew<vtkZooImageComparison> comparison;
  comparison->SetTestData(FloatImage(3, 1, 4, test));
  comparison->SetReferenceData(FloatImage(3, 1, 4, ref));
  comparison->Update();
  ZOO_CHECK(comparison->GetValid());
  ZOO_CHECK(comparison->GetNaNPixels() == 2);
  ZOO_CHECK(comparison->GetNumberOfPixels() == 3);
  ZOO_CHECK(Near(comparison->GetRMSE(), std::sqrt(0.25 / 4.0)));
  ZOO_CHECK(comparison->GetMaxAbsError() == 0.5);
  ZOO_CHECK(comparison->GetPixelsOff() == 1);
  int at[2];
  comparison->GetMaxErrorPixel(at);
  ZOO_CHECK(at[0] == 1 && at[1] == 0);
  auto* diff = vtkFloatArray::SafeDownCast(comparison->GetOutput()->GetPointData()->GetScalars());
  ZOO_CHECK(diff && std::isnan(diff->GetValue(2)) && std::isnan(diff->GetValue(11)));
}

void TestUnsignedChar()
{
  // 255 -> 1 and 0 -> 0 exactly; 128 -> 128/255 against 0.5 differs by 0.5/255 (< 1/255).
  vtkNew<vtkImageData> bytes;
  bytes->SetDimensions(2, 1, 1);
  bytes->AllocateScalars(VTK_UNSIGNED_CHAR, 4);
  auto* b = vtkUnsignedCharArray::SafeDownCast(bytes->GetPointData()->GetScalars());
  const unsigned char values[8] = { 255, 0, 128, 255, 0, 0, 0, 255 };
  for (int i = 0; i < 8; ++i)
  {
    b->SetValue(i, values[i]);
  }
  vtkNew<vtkZooImageComparison> comparison;
  comparison->SetTestData(bytes);
  comparison->SetReferenceData(
    FloatImage(2, 1, 4, { 1.0f, 0.0f, 0.5f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f }));
  comparison->Update();
  const double expected = static_cast<double>(128.0f / 255.0f) - 0.5;
  ZOO_CHECK(comparison->GetValid());
  ZOO_CHECK(Near(comparison->GetMaxAbsError(), expected));
  ZOO_CHECK(Near(comparison->GetRMSE(), std::sqrt(expected * expected / 8.0)));
  ZOO_CHECK(comparison->GetPixelsOff() == 0);
  comparison->SetThreshold(0.5 / 255.0 * 0.99);
  comparison->Update();
  ZOO_CHECK(comparison->GetPixelsOff() == 1);
}
}

int TestZooImageComparison(int, char*[])
{
  TestCore();
  TestAlgorithm();
  TestSizeMismatch();
  TestNaN();
  TestUnsignedChar();

  if (zootest::Failures())
  {
    std::cerr << zootest::Failures() << " assertion(s) failed\n";
    return 1;
  }
  return 0;
}
