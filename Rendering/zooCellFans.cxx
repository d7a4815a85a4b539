#include "zooCellFans.h"

#include "zooSegmentIntegral.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace zoo
{
namespace
{
struct LocalVertex
{
  double P[3]; // world
  double S;    // scalar
  double X, Y, InvW;
  vtkIdType Id; // global point id (corners) or -1 (points made by the near-plane clip)
};

struct LocalTriangle
{
  int V[3];            // outward order
  bool Valid = false;  // of non-zero area on the screen
  bool Front = false;  // turned towards the eye
  double Box[4];       // screen box: x0, x1, y0, y1
  bool Ready = false;
  Plane2 InvW, S, P[3];
  bool FlatReady = false;
  float Plane[4];      // its plane and the scalar's linear function on it, about the origin
  float Scalar[4];
};

// A 2D polygon vertex during the front-over-back clipping.
struct Point2
{
  double X, Y;
};

class FanMaker
{
public:
  FanMaker(const RasterMesh& mesh, const std::vector<ProjectedPoint>& projected,
    const LinearTransferFunction& tf, const RasterView& view, const FanSettings& settings,
    std::vector<FanVertex>& out, FanStatistics& stats)
    : Mesh(mesh)
    , Projected(projected)
    , TF(tf)
    , View(view)
    , Measure(view)
    , Settings(settings)
    , Out(out)
    , Stats(stats)
  {
  }

  void Cell(vtkIdType cell)
  {
    const CellFaceTable* table = FaceTableOf(this->Mesh.Types[cell]);
    const vtkIdType* ids = this->Mesh.Connectivity + this->Mesh.Offsets[cell];
    const vtkIdType npts = this->Mesh.Offsets[cell + 1] - this->Mesh.Offsets[cell];
    if (!table || npts < table->NumberOfPoints)
    {
      ++this->Stats.CellsUndrawable;
      return;
    }
    this->Vertices.clear();
    this->Triangles.clear();
    bool finite = true;
    bool allBeyond = true;
    bool anyBeyond = false;
    for (int v = 0; v < table->NumberOfPoints; ++v)
    {
      const ProjectedPoint& q = this->Projected[ids[v]];
      LocalVertex lv;
      const double* p = this->Mesh.Points + 3 * ids[v];
      lv.P[0] = p[0];
      lv.P[1] = p[1];
      lv.P[2] = p[2];
      lv.S = this->Mesh.CellScalars ? this->Mesh.Scalars[cell] : this->Mesh.Scalars[ids[v]];
      lv.X = q.X;
      lv.Y = q.Y;
      lv.InvW = q.InvW;
      lv.Id = ids[v];
      finite = finite && std::isfinite(lv.S) && q.Finite;
      const bool beyond = q.NearSide > 0.0 && q.InvW > 0.0;
      allBeyond = allBeyond && beyond;
      anyBeyond = anyBeyond || beyond;
      this->Vertices.push_back(lv);
    }
    if (!finite)
    {
      ++this->Stats.CellsTransparent;
      return;
    }
    if (!anyBeyond)
    {
      ++this->Stats.CellsCulled;
      return;
    }
    if (allBeyond)
    {
      for (int f = 0; f < table->NumberOfFaces; ++f)
      {
        ForEachFaceTriangle(ids, *table, f, [this](int a, int b, int c) { this->AddTriangle(a, b, c); });
      }
    }
    else
    {
      this->ClipAtNearPlane(ids, *table);
      ++this->Stats.CellsClipped;
    }
    this->Classify();
    if (allBeyond && table->NumberOfPoints == 4 && this->TetrahedronFans())
    {
      ++this->Stats.CellsDrawn;
      return;
    }
    const std::size_t before = this->Out.size();
    this->Overlay();
    if (this->Out.size() > before)
    {
      ++this->Stats.CellsDrawn;
    }
    else
    {
      ++this->Stats.CellsCulled;
    }
  }

private:
  void AddTriangle(int a, int b, int c)
  {
    LocalTriangle t;
    t.V[0] = a;
    t.V[1] = b;
    t.V[2] = c;
    this->Triangles.push_back(t);
  }

  // The near plane is z + w = 0 in clip space, an affine function of the world point.
  double NearSide(const double p[3]) const
  {
    const double* m = this->View.Composite;
    return (m[8] + m[12]) * p[0] + (m[9] + m[13]) * p[1] + (m[10] + m[14]) * p[2] + m[11] + m[15];
  }

  void Project(LocalVertex& v) const
  {
    const double* m = this->View.Composite;
    double c[4];
    for (int r = 0; r < 4; ++r)
    {
      c[r] = m[4 * r] * v.P[0] + m[4 * r + 1] * v.P[1] + m[4 * r + 2] * v.P[2] + m[4 * r + 3];
    }
    v.InvW = 1.0 / c[3];
    v.X = (c[0] * v.InvW + 1.0) * 0.5 * this->View.Width;
    v.Y = (c[1] * v.InvW + 1.0) * 0.5 * this->View.Height;
  }

  // Cuts the cell at a plane just beyond the near plane: every face polygon is clipped
  // (Sutherland-Hodgman), the new points on the cell's edges shared between the faces, and the
  // cap closing the cut is added, turned towards the eye.
  void ClipAtNearPlane(const vtkIdType* ids, const CellFaceTable& table)
  {
    const int n = table.NumberOfPoints;
    double side[12];
    double largest = 0.0;
    for (int v = 0; v < n; ++v)
    {
      side[v] = this->NearSide(this->Vertices[v].P);
      largest = std::max(largest, std::fabs(side[v]));
    }
    // Just beyond the plane, so that OpenGL's own near clipping leaves the cap alone.
    const double offset = 1e-7 * largest;
    for (int v = 0; v < n; ++v)
    {
      side[v] -= offset;
    }
    std::map<std::pair<int, int>, int> cut; // cell edge -> new local vertex
    auto cutPoint = [&](int u, int v) {
      const std::pair<int, int> key(std::min(u, v), std::max(u, v));
      auto found = cut.find(key);
      if (found != cut.end())
      {
        return found->second;
      }
      const double f = side[u] / (side[u] - side[v]);
      LocalVertex lv;
      const LocalVertex& a = this->Vertices[u];
      const LocalVertex& b = this->Vertices[v];
      for (int k = 0; k < 3; ++k)
      {
        lv.P[k] = a.P[k] + f * (b.P[k] - a.P[k]);
      }
      lv.S = a.S + f * (b.S - a.S);
      lv.Id = -1;
      this->Project(lv);
      this->Vertices.push_back(lv);
      const int index = static_cast<int>(this->Vertices.size()) - 1;
      cut[key] = index;
      return index;
    };
    for (int f = 0; f < table.NumberOfFaces; ++f)
    {
      const int m = table.FaceSize[f];
      const int* face = table.Faces[f];
      std::vector<int> ring;
      for (int k = 0; k < m; ++k)
      {
        const int u = face[k];
        const int v = face[(k + 1) % m];
        if (side[u] > 0.0)
        {
          ring.push_back(u);
        }
        if ((side[u] > 0.0) != (side[v] > 0.0))
        {
          ring.push_back(cutPoint(u, v));
        }
      }
      for (std::size_t k = 1; k + 1 < ring.size(); ++k)
      {
        this->AddTriangle(ring[0], ring[k], ring[k + 1]);
      }
    }
    (void)ids;
    if (cut.size() < 3)
    {
      return;
    }
    // The cap: the new points ordered around their centre so that its normal points towards the
    // eye (against the gradient of the near-plane function).
    const double* m = this->View.Composite;
    double normal[3] = { m[8] + m[12], m[9] + m[13], m[10] + m[14] };
    const double length = Norm(normal);
    for (double& c : normal)
    {
      c /= length;
    }
    const double axis[3] = { std::fabs(normal[0]) < 0.9 ? 1.0 : 0.0,
      std::fabs(normal[0]) < 0.9 ? 0.0 : 1.0, 0.0 };
    double e1[3], e2[3];
    Cross(normal, axis, e1);
    const double l1 = Norm(e1);
    for (double& c : e1)
    {
      c /= l1;
    }
    Cross(normal, e1, e2);
    double centre[3] = { 0, 0, 0 };
    for (const auto& entry : cut)
    {
      for (int k = 0; k < 3; ++k)
      {
        centre[k] += this->Vertices[entry.second].P[k] / cut.size();
      }
    }
    std::vector<std::pair<double, int>> around;
    for (const auto& entry : cut)
    {
      double d[3];
      Sub(this->Vertices[entry.second].P, centre, d);
      around.emplace_back(std::atan2(Dot(d, e2), Dot(d, e1)), entry.second);
    }
    // Increasing angle turns counter-clockwise about +normal; the cap faces -normal.
    std::sort(around.begin(), around.end(),
      [](const std::pair<double, int>& a, const std::pair<double, int>& b) { return a.first > b.first; });
    for (std::size_t k = 1; k + 1 < around.size(); ++k)
    {
      this->AddTriangle(around[0].second, around[k].second, around[k + 1].second);
    }
  }

  void SetUpPlanes(LocalTriangle& t)
  {
    const LocalVertex* q[3] = { &this->Vertices[t.V[0]], &this->Vertices[t.V[1]],
      &this->Vertices[t.V[2]] };
    const ScreenTriangle screen(q[0]->X, q[0]->Y, q[1]->X, q[1]->Y, q[2]->X, q[2]->Y);
    auto plane = [&screen](double v0, double v1, double v2) { return screen.Through(v0, v1, v2); };
    t.InvW = plane(q[0]->InvW, q[1]->InvW, q[2]->InvW);
    t.S = plane(q[0]->S * q[0]->InvW, q[1]->S * q[1]->InvW, q[2]->S * q[2]->InvW);
    for (int k = 0; k < 3; ++k)
    {
      t.P[k] = plane(q[0]->P[k] * q[0]->InvW, q[1]->P[k] * q[1]->InvW, q[2]->P[k] * q[2]->InvW);
    }
    t.Ready = true;
  }

  // The point of triangle t seen at pixel position (x, y): distance along the ray and scalar.
  void SampleAt(LocalTriangle& t, double x, double y, double p[3], double& distance, double& s)
  {
    if (!t.Ready)
    {
      this->SetUpPlanes(t);
    }
    const double w = 1.0 / t.InvW(x, y);
    for (int k = 0; k < 3; ++k)
    {
      p[k] = t.P[k](x, y) * w;
    }
    s = t.S(x, y) * w;
    distance = this->Measure(p);
  }

  // Which triangles turn towards the eye, and their screen boxes.
  void Classify()
  {
    this->Fronts.clear();
    this->Backs.clear();
    for (std::size_t i = 0; i < this->Triangles.size(); ++i)
    {
      LocalTriangle& t = this->Triangles[i];
      const LocalVertex& a = this->Vertices[t.V[0]];
      const LocalVertex& b = this->Vertices[t.V[1]];
      const LocalVertex& c = this->Vertices[t.V[2]];
      const ScreenTriangle screen(a.X, a.Y, b.X, b.Y, c.X, c.Y);
      t.Valid = screen.Valid();
      if (!t.Valid)
      {
        continue;
      }
      t.Front = screen.Det > 0.0;
      t.Box[0] = std::min({ a.X, b.X, c.X });
      t.Box[1] = std::max({ a.X, b.X, c.X });
      t.Box[2] = std::min({ a.Y, b.Y, c.Y });
      t.Box[3] = std::max({ a.Y, b.Y, c.Y });
      (t.Front ? this->Fronts : this->Backs).push_back(static_cast<int>(i));
    }
  }

  void Overlay()
  {
    const std::vector<int>& fronts = this->Fronts;
    const std::vector<int>& backs = this->Backs;
    this->Cache.clear();
    std::vector<Point2>& polygon = this->Polygon;
    std::vector<Point2>& next = this->Next;
    for (int fi : fronts)
    {
      for (int bi : backs)
      {
        LocalTriangle& F = this->Triangles[fi];
        LocalTriangle& B = this->Triangles[bi];
        if (F.Box[1] <= B.Box[0] || B.Box[1] <= F.Box[0] || F.Box[3] <= B.Box[2] ||
          B.Box[3] <= F.Box[2])
        {
          continue;
        }
        // F (counter-clockwise) clipped by each edge of B (made counter-clockwise).
        polygon.clear();
        for (int k = 0; k < 3; ++k)
        {
          polygon.push_back({ this->Vertices[F.V[k]].X, this->Vertices[F.V[k]].Y });
        }
        const int order[3] = { B.V[0], B.V[2], B.V[1] };
        for (int e = 0; e < 3 && polygon.size() >= 3; ++e)
        {
          const LocalVertex& p = this->Vertices[order[e]];
          const LocalVertex& q = this->Vertices[order[(e + 1) % 3]];
          const double dx = q.X - p.X, dy = q.Y - p.Y;
          auto inside = [&](const Point2& r) { return dx * (r.Y - p.Y) - dy * (r.X - p.X); };
          next.clear();
          for (std::size_t k = 0; k < polygon.size(); ++k)
          {
            const Point2& r0 = polygon[k];
            const Point2& r1 = polygon[(k + 1) % polygon.size()];
            const double s0 = inside(r0), s1 = inside(r1);
            if (s0 >= 0.0)
            {
              next.push_back(r0);
            }
            if ((s0 >= 0.0) != (s1 >= 0.0))
            {
              const double f = s0 / (s0 - s1);
              next.push_back({ r0.X + f * (r1.X - r0.X), r0.Y + f * (r1.Y - r0.Y) });
            }
          }
          polygon.swap(next);
        }
        if (polygon.size() < 3)
        {
          continue;
        }
        double area = 0.0;
        for (std::size_t k = 0; k < polygon.size(); ++k)
        {
          const Point2& r0 = polygon[k];
          const Point2& r1 = polygon[(k + 1) % polygon.size()];
          area += r0.X * r1.Y - r1.X * r0.Y;
        }
        if (!(area > 1e-12))
        {
          continue; // the two triangles only touch
        }
        ++this->Stats.Polygons;
        const FanVertex first = this->VertexAt(F, B, polygon[0]);
        FanVertex previous = this->VertexAt(F, B, polygon[1]);
        for (std::size_t k = 2; k < polygon.size(); ++k)
        {
          const FanVertex current = this->VertexAt(F, B, polygon[k]);
          this->Emit(F, B, first, previous, current);
          previous = current;
        }
      }
    }
  }

  // The plane of triangle t and the scalar's linear function on it, about the origin.
  void SetUpFlat(LocalTriangle& t)
  {
    double p[3][3];
    for (int v = 0; v < 3; ++v)
    {
      for (int k = 0; k < 3; ++k)
      {
        p[v][k] = this->Vertices[t.V[v]].P[k] - this->Settings.Origin[k];
      }
    }
    double e1[3], e2[3], n[3];
    Sub(p[1], p[0], e1);
    Sub(p[2], p[0], e2);
    Cross(e1, e2, n);
    const double nn = Dot(n, n);
    const double s0 = this->Vertices[t.V[0]].S;
    const double d1 = this->Vertices[t.V[1]].S - s0;
    const double d2 = this->Vertices[t.V[2]].S - s0;
    // The in-plane gradient: g . e1 = d1, g . e2 = d2, g . n = 0.
    double a[3], b[3], g[3];
    Cross(e2, n, a);
    Cross(n, e1, b);
    for (int k = 0; k < 3; ++k)
    {
      g[k] = nn > 0.0 ? (d1 * a[k] + d2 * b[k]) / nn : 0.0;
    }
    const double length = std::sqrt(nn);
    for (int k = 0; k < 3; ++k)
    {
      t.Plane[k] = static_cast<float>(length > 0.0 ? n[k] / length : 0.0);
      t.Scalar[k] = static_cast<float>(g[k]);
    }
    t.Plane[3] = static_cast<float>(length > 0.0 ? Dot(n, p[0]) / length : 0.0);
    t.Scalar[3] = static_cast<float>(s0 - Dot(g, p[0]));
    t.FlatReady = true;
  }

  // Emits one triangle of the polygon where F lies over B.
  void Emit(LocalTriangle& F, LocalTriangle& B, FanVertex a, FanVertex b, FanVertex c)
  {
    if (!F.FlatReady)
    {
      this->SetUpFlat(F);
    }
    if (!B.FlatReady)
    {
      this->SetUpFlat(B);
    }
    // Window positions of the corners, from the clip coordinates OpenGL gets: a corner two
    // triangles share gives both the same numbers.
    FanVertex* corners[3] = { &a, &b, &c };
    double x[3], y[3];
    for (int k = 0; k < 3; ++k)
    {
      const float* clip = corners[k]->Clip;
      x[k] = (static_cast<double>(clip[0]) / clip[3] + 1.0) * 0.5 * this->View.Width;
      y[k] = (static_cast<double>(clip[1]) / clip[3] + 1.0) * 0.5 * this->View.Height;
    }
    const ScreenTriangle screen(x[0], y[0], x[1], y[1], x[2], y[2]);
    if (!screen.Valid())
    {
      return; // covers no pixel centre
    }
    const double area = screen.Det;
    float edges[3][3];
    for (int k = 0; k < 3; ++k)
    {
      // Edge k from corner p to corner q, counter-clockwise; computed from the lexicographically
      // first of its ends, so that the triangle on its other side gets exactly the negation.
      int p = (k + 1) % 3, q = (k + 2) % 3;
      double sign = area > 0.0 ? 1.0 : -1.0;
      if (x[q] < x[p] || (x[q] == x[p] && y[q] < y[p]))
      {
        std::swap(p, q);
        sign = -sign;
      }
      const double ea = y[p] - y[q], eb = x[q] - x[p];
      const double length = std::sqrt(ea * ea + eb * eb);
      const double ec = -(ea * x[p] + eb * y[p]);
      edges[k][0] = static_cast<float>(sign * ea / length);
      edges[k][1] = static_cast<float>(sign * eb / length);
      edges[k][2] = static_cast<float>(sign * ec / length);
    }
    for (FanVertex* v : corners)
    {
      for (int k = 0; k < 4; ++k)
      {
        v->FrontPlane[k] = F.Plane[k];
        v->FrontScalar[k] = F.Scalar[k];
        v->BackPlane[k] = B.Plane[k];
        v->BackScalar[k] = B.Scalar[k];
      }
      std::copy(&edges[0][0], &edges[0][0] + 9, &v->Edges[0][0]);
      this->Out.push_back(*v);
    }
  }

  // The fan vertex of the segment from front point pf (distance tf, scalar sf) to the back
  // (distance tb, scalar sb) on one ray.
  FanVertex Segment(const double pf[3], double tf, double sf, double tb, double sb)
  {
    FanVertex out;
    const double thickness = tb - tf;
    const bool thick = thickness > 1e-14 * (std::fabs(tf) + std::fabs(tb));
    double rgb[3], extinction;
    if (!this->Settings.VertexColors)
    {
      rgb[0] = rgb[1] = rgb[2] = 0.0; // the fragments integrate
      this->Stats.Integrations += thick ? 1 : 0;
    }
    else if (!thick)
    {
      this->TF.Evaluate(sf, rgb, extinction);
    }
    else
    {
      double rgba[4];
      IntegrateLinearSegment(this->TF, sf, sb, thickness, rgba);
      ++this->Stats.Integrations;
      const double alpha = rgba[3];
      if (alpha > 0.0)
      {
        for (int k = 0; k < 3; ++k)
        {
          rgb[k] = rgba[k] / alpha;
        }
      }
      else
      {
        this->TF.Evaluate(0.5 * (sf + sb), rgb, extinction);
      }
    }
    for (int k = 0; k < 3; ++k)
    {
      out.Color[k] = static_cast<float>(rgb[k]);
    }
    const double* m = this->View.Composite;
    for (int row = 0; row < 4; ++row)
    {
      out.Clip[row] = static_cast<float>(
        m[4 * row] * pf[0] + m[4 * row + 1] * pf[1] + m[4 * row + 2] * pf[2] + m[4 * row + 3]);
    }
    return out;
  }

  // Perspective-correct interpolation between local vertices v[0..n) with screen-space weights
  // `weight`: the world point, its distance along the ray and its scalar.
  void Interpolate(const int* v, const double* weight, int n, double p[3], double& distance,
    double& scalar) const
  {
    double invW = 0.0, s = 0.0, q[3] = { 0, 0, 0 };
    for (int i = 0; i < n; ++i)
    {
      const LocalVertex& lv = this->Vertices[v[i]];
      const double f = weight[i] * lv.InvW;
      invW += f;
      s += f * lv.S;
      for (int k = 0; k < 3; ++k)
      {
        q[k] += f * lv.P[k];
      }
    }
    for (int k = 0; k < 3; ++k)
    {
      p[k] = q[k] / invW;
    }
    scalar = s / invW;
    distance = this->Measure(p);
  }

  // Twice the signed screen area of local vertices (a, b, c).
  double Turn(int a, int b, int c) const
  {
    const LocalVertex& p = this->Vertices[a];
    const LocalVertex& q = this->Vertices[b];
    const LocalVertex& r = this->Vertices[c];
    return (q.X - p.X) * (r.Y - p.Y) - (q.Y - p.Y) * (r.X - p.X);
  }

  FanVertex Thin(int v)
  {
    const LocalVertex& lv = this->Vertices[v];
    const double t = this->Measure(lv.P);
    return this->Segment(lv.P, t, lv.S, t, lv.S);
  }

  FanVertex Thick(const double pa[3], double ta, double sa, const double pb[3], double tb, double sb)
  {
    return ta <= tb ? this->Segment(pa, ta, sa, tb, sb) : this->Segment(pb, tb, sb, ta, sa);
  }

  // A tetrahedron wholly beyond the near plane: the Shirley-Tuchman classes directly (one
  // corner inside the triangle of the other three: three triangles around it; two edges crossing:
  // four triangles around the crossing), one integration per cell. Triangles[f] is face f of the
  // tetrahedron's table, which is the face opposite corner FaceOpposite^-1. False for a projection
  // on the border between the classes (or an edge-on face), which the general overlay then takes.
  bool TetrahedronFans()
  {
    // The face (index into Triangles) that does not hold corner m.
    static const int faceWithout[4] = { 2, 3, 1, 0 };
    for (const LocalTriangle& t : this->Triangles)
    {
      if (!t.Valid)
      {
        return false;
      }
    }
    // The front and back face over a fan triangle: two faces, one of each turn.
    auto pair = [this](int f, int g, LocalTriangle*& front, LocalTriangle*& back) {
      LocalTriangle& a = this->Triangles[f];
      LocalTriangle& b = this->Triangles[g];
      if (a.Front == b.Front)
      {
        return false;
      }
      front = a.Front ? &a : &b;
      back = a.Front ? &b : &a;
      return true;
    };
    static const int opposite[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
    for (int i = 0; i < 4; ++i)
    {
      const int* o = opposite[i];
      const double area = this->Turn(o[0], o[1], o[2]);
      if (area == 0.0)
      {
        continue;
      }
      const double w0 = this->Turn(i, o[1], o[2]) / area;
      const double w1 = this->Turn(o[0], i, o[2]) / area;
      const double w2 = this->Turn(o[0], o[1], i) / area;
      if (!(w0 > 0.0 && w1 > 0.0 && w2 > 0.0))
      {
        continue;
      }
      // Corner i inside: triangle (i, o[k], o[k+1]) lies between the face without the third
      // rim corner and the face without i.
      LocalTriangle* front[3];
      LocalTriangle* back[3];
      for (int k = 0; k < 3; ++k)
      {
        if (!pair(faceWithout[o[(k + 2) % 3]], faceWithout[i], front[k], back[k]))
        {
          return false;
        }
      }
      double pb[3], tb, sb;
      const double weight[3] = { w0, w1, w2 };
      this->Interpolate(o, weight, 3, pb, tb, sb);
      const LocalVertex& lv = this->Vertices[i];
      const FanVertex centre = this->Thick(lv.P, this->Measure(lv.P), lv.S, pb, tb, sb);
      const FanVertex rim[3] = { this->Thin(o[0]), this->Thin(o[1]), this->Thin(o[2]) };
      for (int k = 0; k < 3; ++k)
      {
        this->Emit(*front[k], *back[k], centre, rim[k], rim[(k + 1) % 3]);
      }
      ++this->Stats.Polygons;
      return true;
    }
    static const int pairs[3][4] = { { 0, 1, 2, 3 }, { 0, 2, 1, 3 }, { 0, 3, 1, 2 } };
    for (const auto& e : pairs)
    {
      const int a = e[0], b = e[1], c = e[2], d = e[3];
      const double abc = this->Turn(a, b, c), abd = this->Turn(a, b, d);
      const double cda = this->Turn(c, d, a), cdb = this->Turn(c, d, b);
      if (!((abc > 0.0 && abd < 0.0) || (abc < 0.0 && abd > 0.0)) ||
        !((cda > 0.0 && cdb < 0.0) || (cda < 0.0 && cdb > 0.0)))
      {
        continue;
      }
      // Around the silhouette a, c, b, d; the fan triangle (x, r, r') lies between the two faces
      // that hold both rim corners.
      const int rimCorners[4] = { a, c, b, d };
      LocalTriangle* front[4];
      LocalTriangle* back[4];
      for (int k = 0; k < 4; ++k)
      {
        const int r0 = rimCorners[k], r1 = rimCorners[(k + 1) % 4];
        int missing[2], m = 0;
        for (int v = 0; v < 4; ++v)
        {
          if (v != r0 && v != r1)
          {
            missing[m++] = v;
          }
        }
        if (!pair(faceWithout[missing[0]], faceWithout[missing[1]], front[k], back[k]))
        {
          return false;
        }
      }
      // The crossing at screen fraction u along a-b and v along c-d.
      const double u = cda / (cda - cdb);
      const double v = abc / (abc - abd);
      const int ab[2] = { a, b }, cd[2] = { c, d };
      const double wu[2] = { 1.0 - u, u }, wv[2] = { 1.0 - v, v };
      double p1[3], t1, s1, p2[3], t2, s2;
      this->Interpolate(ab, wu, 2, p1, t1, s1);
      this->Interpolate(cd, wv, 2, p2, t2, s2);
      const FanVertex centre = this->Thick(p1, t1, s1, p2, t2, s2);
      const FanVertex rim[4] = { this->Thin(a), this->Thin(c), this->Thin(b), this->Thin(d) };
      for (int k = 0; k < 4; ++k)
      {
        this->Emit(*front[k], *back[k], centre, rim[k], rim[(k + 1) % 4]);
      }
      ++this->Stats.Polygons;
      return true;
    }
    return false;
  }

  // What the GPU gets at polygon vertex r: the segment from F to B there, integrated.
  FanVertex VertexAt(LocalTriangle& F, LocalTriangle& B, const Point2& r)
  {
    for (const auto& c : this->Cache)
    {
      if (c.first.X == r.X && c.first.Y == r.Y)
      {
        return c.second;
      }
    }
    double pf[3], pb[3], tf, tb, sf, sb;
    this->SampleAt(F, r.X, r.Y, pf, tf, sf);
    this->SampleAt(B, r.X, r.Y, pb, tb, sb);
    const FanVertex out = this->Segment(pf, tf, sf, tb, sb);
    this->Cache.emplace_back(r, out);
    return out;
  }

  const RasterMesh& Mesh;
  const std::vector<ProjectedPoint>& Projected;
  const LinearTransferFunction& TF;
  const RasterView& View;
  RayMeasure Measure;
  const FanSettings& Settings;
  std::vector<FanVertex>& Out;
  FanStatistics& Stats;
  std::vector<LocalVertex> Vertices;
  std::vector<LocalTriangle> Triangles;
  std::vector<std::pair<Point2, FanVertex>> Cache;
  std::vector<int> Fronts, Backs;        // scratch of Overlay, kept between cells
  std::vector<Point2> Polygon, Next;
};
}

void BuildCellFans(const RasterMesh& mesh, const std::vector<ProjectedPoint>& projected,
  const LinearTransferFunction& tf, const RasterView& view, const FanSettings& settings,
  const vtkIdType* order, vtkIdType begin, vtkIdType end, std::vector<FanVertex>& out,
  FanStatistics& stats)
{
  FanMaker maker(mesh, projected, tf, view, settings, out, stats);
  for (vtkIdType k = begin; k < end; ++k)
  {
    maker.Cell(order[k]);
  }
}
}
