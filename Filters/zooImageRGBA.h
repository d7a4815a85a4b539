/**
 * @file zooImageRGBA.h
 * @brief Converts the point scalars of a vtkImageData to interleaved RGBA floats.
 *
 * Shared by vtkZooEXRWriter and vtkZooImageComparison so that both read images the same way:
 * 1 component = grey (A = 1), 2 = grey + alpha, 3 = RGB (A = 1), 4 = RGBA; unsigned char is
 * divided by 255, unsigned short (16-bit PNG) by 65535, every other type is converted to float
 * unscaled (NaN and Inf kept). Rows stay
 * in VTK order (row 0 at the bottom).
 *
 * Private header of ZooVolume::Filters (not installed).
 */
#ifndef zooImageRGBA_h
#define zooImageRGBA_h

#include "vtkDataArray.h" // For vtkDataArray
#include "vtkImageData.h" // For vtkImageData
#include "vtkPointData.h" // For vtkPointData
#include "vtkType.h"      // For VTK_UNSIGNED_CHAR, VTK_UNSIGNED_SHORT

#include <string> // For std::string
#include <vector> // For std::vector

namespace zoo
{

template <typename T>
void ExpandToRGBA(const T* in, vtkIdType numberOfPixels, int nc, float scale, float* out)
{
  for (vtkIdType p = 0; p < numberOfPixels; ++p, in += nc, out += 4)
  {
    float v[4] = { 0.0f, 0.0f, 0.0f, 1.0f };
    for (int c = 0; c < nc; ++c)
    {
      v[c] = static_cast<float>(in[c]);
      if (scale != 1.0f)
      {
        v[c] /= scale;
      }
    }
    if (nc <= 2)
    {
      // Grey (and alpha): spread the grey over R, G, B.
      v[3] = nc == 2 ? v[1] : 1.0f;
      v[1] = v[0];
      v[2] = v[0];
    }
    out[0] = v[0];
    out[1] = v[1];
    out[2] = v[2];
    out[3] = v[3];
  }
}

/**
 * Fills @p rgba with the point scalars of @p image (4 floats a pixel, x fastest). Returns false
 * with a message in @p error when the image has no scalars, an empty extent or 0 or more than 4
 * components.
 */
inline bool ImageToRGBA(vtkImageData* image, std::vector<float>& rgba, std::string& error)
{
  int dims[3];
  image->GetDimensions(dims);
  const vtkIdType n = static_cast<vtkIdType>(dims[0]) * dims[1] * dims[2];
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  if (n <= 0 || dims[0] <= 0 || dims[1] <= 0 || dims[2] <= 0)
  {
    error = "the image has an empty extent";
    return false;
  }
  if (!scalars || scalars->GetNumberOfTuples() < n)
  {
    error = "the image has no point scalars covering its extent";
    return false;
  }
  const int nc = scalars->GetNumberOfComponents();
  if (nc < 1 || nc > 4)
  {
    error = "the image has " + std::to_string(nc) + " components (1 to 4 are supported)";
    return false;
  }
  rgba.resize(static_cast<std::size_t>(n) * 4);
  // Integer images are normalized by their full scale: 8-bit by 255, 16-bit (PNG) by 65535.
  const float scale = scalars->GetDataType() == VTK_UNSIGNED_CHAR ? 255.0f
    : scalars->GetDataType() == VTK_UNSIGNED_SHORT                ? 65535.0f
                                                                  : 1.0f;
  switch (scalars->GetDataType())
  {
    vtkTemplateMacro(ExpandToRGBA(static_cast<const VTK_TT*>(scalars->GetVoidPointer(0)), n, nc,
      scale, rgba.data()));
    default:
      error = std::string("unsupported scalar type ") + scalars->GetDataTypeAsString();
      return false;
  }
  return true;
}

} // namespace zoo

#endif
// VTK-HeaderTest-Exclude: zooImageRGBA.h
