// Viewing rays of zoo-reference, one per pixel, as VTK rasterizes: pixel (i, j) has its centre at
// (i + 0.5, j + 0.5) with row 0 at the bottom, and the camera's composite projection matrix
// (world -> normalized device coordinates) decides where that centre looks.
#ifndef zooRay_h
#define zooRay_h

#include <cmath>

namespace zoo
{
// A ray x(t) = Origin + t Direction with a unit Direction; t is the distance from the eye (or,
// for a parallel projection, from the plane through the eye facing the view direction).
struct Ray
{
  double Origin[3];
  double Direction[3];

  void At(double t, double x[3]) const
  {
    for (int k = 0; k < 3; ++k)
    {
      x[k] = this->Origin[k] + t * this->Direction[k];
    }
  }
};

// Generates the pixel rays of a camera from the inverse of its composite projection matrix
// (row-major 4x4, as vtkMatrix4x4 stores it), its position and its view direction.
class RayCamera
{
public:
  RayCamera(const double inverseComposite[16], const double eye[3], const double viewDirection[3],
    bool parallel, int width, int height)
    : Parallel(parallel)
    , Width(width)
    , Height(height)
  {
    double length = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      this->Eye[k] = eye[k];
      length += viewDirection[k] * viewDirection[k];
    }
    length = std::sqrt(length);
    for (int k = 0; k < 3; ++k)
    {
      this->View[k] = viewDirection[k] / length;
    }
    for (int k = 0; k < 16; ++k)
    {
      this->Inverse[k] = inverseComposite[k];
    }
  }

  int GetWidth() const { return this->Width; }
  int GetHeight() const { return this->Height; }
  bool GetParallel() const { return this->Parallel; }
  const double* GetEye() const { return this->Eye; }
  const double* GetViewDirection() const { return this->View; }

  // The ray through the centre of pixel (i, j).
  Ray PixelRay(int i, int j) const { return this->RayAt(i + 0.5, j + 0.5); }

  // The ray through image position (x, y) in pixels (0, 0 the bottom-left corner).
  Ray RayAt(double x, double y) const
  {
    const double ndcX = 2.0 * x / this->Width - 1.0;
    const double ndcY = 2.0 * y / this->Height - 1.0;
    double nearPoint[3];
    double farPoint[3];
    this->Unproject(ndcX, ndcY, -1.0, nearPoint);
    this->Unproject(ndcX, ndcY, 1.0, farPoint);
    Ray ray;
    double length = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      ray.Direction[k] = farPoint[k] - nearPoint[k];
      length += ray.Direction[k] * ray.Direction[k];
    }
    length = std::sqrt(length);
    for (int k = 0; k < 3; ++k)
    {
      ray.Direction[k] /= length;
    }
    if (this->Parallel)
    {
      // Start on the plane of the eye, so that t is the depth in front of the camera.
      double depth = 0.0;
      for (int k = 0; k < 3; ++k)
      {
        depth += (nearPoint[k] - this->Eye[k]) * this->View[k];
      }
      for (int k = 0; k < 3; ++k)
      {
        ray.Origin[k] = nearPoint[k] - depth * this->View[k];
      }
    }
    else
    {
      for (int k = 0; k < 3; ++k)
      {
        ray.Origin[k] = this->Eye[k];
      }
    }
    return ray;
  }

private:
  void Unproject(double x, double y, double z, double out[3]) const
  {
    const double* m = this->Inverse;
    double h[4];
    for (int r = 0; r < 4; ++r)
    {
      h[r] = m[4 * r] * x + m[4 * r + 1] * y + m[4 * r + 2] * z + m[4 * r + 3];
    }
    for (int k = 0; k < 3; ++k)
    {
      out[k] = h[k] / h[3];
    }
  }

  double Inverse[16];
  double Eye[3];
  double View[3];
  bool Parallel;
  int Width;
  int Height;
};
}

#endif
