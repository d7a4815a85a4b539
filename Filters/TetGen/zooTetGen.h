// What the mesher and the polyhedron tetrahedralizer share of TetGen: one facet of one polygon,
// and one run with its failures in words for our messages (Debian's libtet, built as a library,
// throws its error codes as an int).
#ifndef zooTetGen_h
#define zooTetGen_h

#include <tetgen.h>

#include <new>
#include <string>

namespace zoo
{
inline std::string TetGenErrorText(int code)
{
  switch (code)
  {
    case 1:
      return "TetGen ran out of memory (the target is too large for this machine)";
    case 2:
      return "TetGen reported an internal error";
    case 3:
      return "the surface intersects itself (TetGen found intersecting faces)";
    case 4:
      return "the surface has a feature too small for TetGen's tolerance";
    case 5:
      return "the surface has two faces too close to each other (or intersecting)";
    case 10:
      return "TetGen rejected the input surface";
    default:
      return "TetGen failed with code " + std::to_string(code);
  }
}

/// Makes `facet` one polygon of the `n` point indices `ids`.
template <class Id>
void SetPolygonFacet(tetgenio::facet* facet, const Id* ids, int n)
{
  tetgenio::init(facet);
  facet->numberofpolygons = 1;
  facet->polygonlist = new tetgenio::polygon[1];
  tetgenio::polygon* polygon = &facet->polygonlist[0];
  tetgenio::init(polygon);
  polygon->numberofvertices = n;
  polygon->vertexlist = new int[n];
  for (int k = 0; k < n; ++k)
  {
    polygon->vertexlist[k] = static_cast<int>(ids[k]);
  }
}

/// tetrahedralize(switches, in, out); returns "" or what went wrong (`outOfMemory` for that).
inline std::string RunTetGen(char* switches, tetgenio* in, tetgenio* out, const char* outOfMemory)
{
  try
  {
    tetrahedralize(switches, in, out);
  }
  catch (int code)
  {
    return TetGenErrorText(code);
  }
  catch (const std::bad_alloc&)
  {
    return outOfMemory;
  }
  catch (...)
  {
    return "TetGen failed with an unknown exception";
  }
  return std::string();
}

/// Runs TetGen's self-intersection detection (switches "pdQz": it reports intersecting faces in
/// trifacelist and returns without meshing) on `in`. Returns "" or what went wrong; `faces` gets
/// the number of faces that intersect others. Why first: a failing meshing run of TetGen 1.5
/// frees its memory twice while its exception unwinds, so a self-intersection must not reach it.
inline std::string DetectSelfIntersections(tetgenio* in, const char* outOfMemory, int& faces)
{
  char detect[] = "pdQz";
  tetgenio intersections;
  faces = 0;
  const std::string failure = RunTetGen(detect, in, &intersections, outOfMemory);
  if (failure.empty())
  {
    faces = intersections.numberoftrifaces;
  }
  return failure;
}
}

#endif
