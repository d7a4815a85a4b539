#include "vtkZooRenderCapture.h"

#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkUnsignedCharArray.h"
#include "vtkZooEXRWriter.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkZooRenderCapture);

//------------------------------------------------------------------------------
vtkZooRenderCapture::vtkZooRenderCapture() = default;

//------------------------------------------------------------------------------
vtkZooRenderCapture::~vtkZooRenderCapture() = default;

//------------------------------------------------------------------------------
vtkImageData* vtkZooRenderCapture::Capture(vtkRenderWindow* window)
{
  if (!window)
  {
    vtkErrorMacro("Capture: no render window");
    return nullptr;
  }
  const int* size = window->GetSize();
  const int w = size[0];
  const int h = size[1];
  if (w <= 0 || h <= 0)
  {
    vtkErrorMacro("Capture: the window has no size (" << w << "x" << h << ")");
    return nullptr;
  }
  vtkNew<vtkFloatArray> pixels;
  pixels->SetNumberOfComponents(4);
  // Read the buffer that was just rendered into (the back buffer unless the window swapped).
  const int front = window->GetSwapBuffers() ? 0 : 1;
  if (!window->GetRGBAPixelData(0, 0, w - 1, h - 1, front, pixels) ||
    pixels->GetNumberOfTuples() != static_cast<vtkIdType>(w) * h)
  {
    // Some windows answer only from the front buffer after a swap: try that before giving up.
    if (!window->GetRGBAPixelData(0, 0, w - 1, h - 1, 1 - front, pixels) ||
      pixels->GetNumberOfTuples() != static_cast<vtkIdType>(w) * h)
    {
      vtkErrorMacro("Capture: reading " << w << "x" << h << " RGBA pixels from the window failed");
      return nullptr;
    }
  }
  pixels->SetName("RGBA");
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(w, h, 1);
  image->GetPointData()->SetScalars(pixels);
  this->Image = image;
  this->Modified();
  return this->Image;
}

//------------------------------------------------------------------------------
vtkImageData* vtkZooRenderCapture::GetImage()
{
  return this->Image;
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkImageData> vtkZooRenderCapture::CompositeOver(
  vtkImageData* premultipliedRGBA, const double background[3])
{
  if (!premultipliedRGBA || !background)
  {
    return nullptr;
  }
  vtkFloatArray* rgba =
    vtkFloatArray::SafeDownCast(premultipliedRGBA->GetPointData()->GetScalars());
  if (!rgba || rgba->GetNumberOfComponents() != 4)
  {
    return nullptr;
  }
  int dims[3];
  premultipliedRGBA->GetDimensions(dims);
  const vtkIdType n = rgba->GetNumberOfTuples();
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetName("RGB");
  rgb->SetNumberOfComponents(3);
  rgb->SetNumberOfTuples(n);
  const float* in = rgba->GetPointer(0);
  unsigned char* out = rgb->GetPointer(0);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double a = in[4 * i + 3];
    for (int c = 0; c < 3; ++c)
    {
      double v = in[4 * i + c] + (1.0 - a) * background[c];
      if (!(v > 0.0)) // also catches NaN
      {
        v = 0.0;
      }
      v = std::min(v, 1.0);
      out[3 * i + c] = static_cast<unsigned char>(std::lround(v * 255.0));
    }
  }
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(dims);
  image->SetOrigin(premultipliedRGBA->GetOrigin());
  image->SetSpacing(premultipliedRGBA->GetSpacing());
  image->GetPointData()->SetScalars(rgb);
  return image;
}

//------------------------------------------------------------------------------
bool vtkZooRenderCapture::WriteEXR(const char* fileName)
{
  if (!this->Image)
  {
    vtkErrorMacro("WriteEXR: nothing captured yet");
    return false;
  }
  if (!fileName || !*fileName)
  {
    vtkErrorMacro("WriteEXR: no file name");
    return false;
  }
  vtkNew<vtkZooEXRWriter> writer;
  writer->SetInputData(this->Image);
  writer->SetFileName(fileName);
  writer->Write();
  if (writer->GetErrorCode() != 0)
  {
    vtkErrorMacro("WriteEXR: writing " << fileName << " failed (error code "
                                       << writer->GetErrorCode() << ")");
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
double vtkZooRenderCapture::NonBackgroundFraction(vtkImageData* image, double threshold)
{
  vtkDataArray* scalars = image ? image->GetPointData()->GetScalars() : nullptr;
  if (!scalars || scalars->GetNumberOfTuples() == 0)
  {
    return 0.0;
  }
  const vtkIdType n = scalars->GetNumberOfTuples();
  const int nc = scalars->GetNumberOfComponents();
  vtkIdType count = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    for (int c = 0; c < nc; ++c)
    {
      if (scalars->GetComponent(i, c) > threshold)
      {
        ++count;
        break;
      }
    }
  }
  return static_cast<double>(count) / static_cast<double>(n);
}

//------------------------------------------------------------------------------
double vtkZooRenderCapture::NonBackgroundFraction(
  vtkImageData* image, const double background[3], double threshold)
{
  vtkDataArray* scalars = image ? image->GetPointData()->GetScalars() : nullptr;
  if (!scalars || scalars->GetNumberOfTuples() == 0 || !background)
  {
    return 0.0;
  }
  const vtkIdType n = scalars->GetNumberOfTuples();
  const int nc = std::min(scalars->GetNumberOfComponents(), 3);
  vtkIdType count = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    for (int c = 0; c < nc; ++c)
    {
      if (std::abs(scalars->GetComponent(i, c) - background[c]) > threshold)
      {
        ++count;
        break;
      }
    }
  }
  return static_cast<double>(count) / static_cast<double>(n);
}

//------------------------------------------------------------------------------
void vtkZooRenderCapture::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Image: " << this->Image.GetPointer() << "\n";
}
