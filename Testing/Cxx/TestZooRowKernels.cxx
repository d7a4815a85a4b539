// The convex cells' row samplers alone (zooRowKernels.h): for faces of two triangles each, split
// somewhere along the row, the generic sampler (HullRowSampler: any number of faces, one loop
// per face through the row buffers) and the unrolled one for 5 and 6 faces (HullOfFaces) give
// the same segments, each against a plain reference written here: per pixel the farthest front
// face and the nearest back face, each face's value that of its triangle there. Every split
// of the faces between front and back, perspective and parallel, baseline and AVX2 loops.
#include "zooRowKernels.h"
#include "zooTestSupport.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <vector>

namespace
{
struct Random
{
  std::uint32_t Seed = 99;
  double Next(double lo, double hi)
  {
    this->Seed = this->Seed * 1664525u + 1013904223u;
    return lo + (hi - lo) * (static_cast<double>(this->Seed >> 8) / 16777216.0);
  }
};

// The value of face f's triangle at x: 1/w, scalar/w, distance.
void FaceAt(const double* face, double x, double& invW, double& sw, double& t)
{
  const double* p = x <= face[12] ? face : face + 6;
  invW = p[0] + p[1] * x;
  sw = p[2] + p[3] * x;
  t = p[4] + p[5] * x;
}
}

int TestZooRowKernels(int, char*[])
{
  constexpr int Width = 37; // odd: the vector loops' remainders too
  const double x0c = 10.5;
  std::vector<double> rayScale(Width), trans(Width, 1.0);
  Random random;
  for (double& r : rayScale)
  {
    r = random.Next(0.9, 1.1);
  }
  zoo::CellTransfer transfer;
  transfer.Linear = true;
  transfer.Base = 0.0;
  transfer.Extinction = 0.8;
  transfer.ExtinctionSlope = 0.3;
  zoo::SamplingFrame frame{ rayScale.data(), nullptr, trans.data(), 0.5, 0.0 };
  int compared = 0;
  for (int wide = 0; wide < 2; ++wide)
  {
    const zoo::RowKernels& kernels = zoo::RowKernelsFor(wide == 1);
    for (int parallel = 0; parallel < 2; ++parallel)
    {
      for (int faces = 5; faces <= 6; ++faces)
      {
        for (int front = 1; front < faces; ++front)
        {
          const int back = faces - front;
          // Faces of random planes of 1/w, scalar/w and distance (the front ones nearer than the
          // back ones, their order changing along the row), each split at a random pixel.
          std::vector<double> frontFaces(zoo::kHullFaceValues * front);
          std::vector<double> backFaces(zoo::kHullFaceValues * back);
          for (auto* side : { &frontFaces, &backFaces })
          {
            const bool isFront = side == &frontFaces;
            for (std::size_t f = 0; f < side->size() / zoo::kHullFaceValues; ++f)
            {
              double* p = side->data() + zoo::kHullFaceValues * f;
              for (int t = 0; t < 2; ++t)
              {
                double* q = p + 6 * t;
                q[0] = (isFront ? 0.6 : 0.3) + random.Next(-0.05, 0.05);
                q[1] = random.Next(-0.001, 0.001);
                q[2] = random.Next(0.0, 0.5);
                q[3] = random.Next(-0.01, 0.01);
                q[4] = (isFront ? 1.0 : 2.0) + random.Next(-0.2, 0.2);
                q[5] = random.Next(-0.005, 0.005);
              }
              p[12] = x0c + std::floor(random.Next(-2.0, Width + 2.0)); // may lie off the row
            }
          }
          std::vector<double> out[2][5];
          for (auto& run : out)
          {
            for (auto& buffer : run)
            {
              buffer.assign(Width, -7.0);
            }
          }
          std::vector<double> planes[6];
          for (auto& buffer : planes)
          {
            buffer.assign(Width, 0.0);
          }
          const zoo::RowPlanes rowPlanes{ planes[0].data(), planes[1].data(), planes[2].data(),
            planes[3].data(), planes[4].data(), planes[5].data() };
          const int projection = parallel * 2;
          for (int run = 0; run < 2; ++run)
          {
            const zoo::RowSegments segments{ out[run][0].data(), out[run][1].data(),
              out[run][2].data(), out[run][3].data(), out[run][4].data() };
            if (run == 0)
            {
              kernels.Hull[projection](frontFaces.data(), front, backFaces.data(), back, x0c,
                rowPlanes, frame, 0, transfer, segments, 0, Width - 1);
            }
            else
            {
              kernels.HullOfFaces[faces - 5][front - 1][projection](frontFaces.data(),
                backFaces.data(), x0c, frame, 0, transfer, segments, 0, Width - 1);
            }
          }
          // The reference: the scalars and length at each pixel.
          double largest = 0.0;
          int live = 0;
          for (int i = 0; i < Width; ++i)
          {
            const double x = x0c + i;
            double entry[3] = { 0, 0, 0 }, exit[3] = { 0, 0, 0 };
            for (int f = 0; f < front; ++f)
            {
              double v[3];
              FaceAt(&frontFaces[zoo::kHullFaceValues * f], x, v[0], v[1], v[2]);
              const bool take = f == 0 || (parallel ? v[2] > entry[2] : v[0] < entry[0]);
              if (take)
              {
                std::copy(v, v + 3, entry);
              }
            }
            for (int f = 0; f < back; ++f)
            {
              double v[3];
              FaceAt(&backFaces[zoo::kHullFaceValues * f], x, v[0], v[1], v[2]);
              const bool take = f == 0 || (parallel ? v[2] < exit[2] : v[0] > exit[0]);
              if (take)
              {
                std::copy(v, v + 3, exit);
              }
            }
            const double tf = parallel ? entry[2] : (1.0 / entry[0] - 0.5) * rayScale[i];
            const double tb = parallel ? exit[2] : (1.0 / exit[0] - 0.5) * rayScale[i];
            const bool on = tb > tf;
            live += on ? 1 : 0;
            const double expected[3] = { on ? entry[1] / entry[0] : 0.0,
              on ? exit[1] / exit[0] : 0.0, on ? tb - tf : 0.0 };
            for (int run = 0; run < 2; ++run)
            {
              for (int k = 0; k < 3; ++k)
              {
                largest = std::max(largest, std::fabs(out[run][k][i] - expected[k]));
              }
            }
          }
          ++compared;
          ZOO_CHECK(live > Width / 2, "most pixels have a segment");
          ZOO_CHECK(largest <= 1e-12,
            "hull samplers, " + std::to_string(front) + " of " + std::to_string(faces) +
              " faces in front" + (parallel ? ", parallel" : ", perspective") +
              (wide ? ", AVX2" : "") + ": the reference's segments (largest difference " +
              std::to_string(largest) + ")");
        }
      }
    }
  }
  std::cout << compared << " face splits compared, generic and unrolled samplers\n";
  ZOO_CHECK(compared == 2 * 2 * (4 + 5));
  if (zootest::Failures() > 0)
  {
    std::cerr << zootest::Failures() << " check(s) failed\n";
    return 1;
  }
  return 0;
}
