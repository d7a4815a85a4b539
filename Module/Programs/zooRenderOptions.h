// The command line of zoo-render: names, defaults and parsing (no VTK here, so it stays testable).
#ifndef zooRenderOptions_h
#define zooRenderOptions_h

#include <string>
#include <vector>

struct ZooRenderOptions
{
  std::string Input;              // --input FILE (empty: the bundled default dataset)
  std::string Array;              // --array NAME (empty: see zoo-render --help)
  std::string Mapper = "vtk-bunyk"; // --mapper
  int Width = 512;                // --size WxH
  int Height = 512;
  int Frames = 1;                 // --frames N
  double Azimuth = 5.0;           // --azimuth DEG between frames
  double Elevation = 25.0;        // --elevation DEG
  double StartAzimuth = 30.0;     // --start-azimuth DEG (before the first frame)
  double Zoom = 1.0;              // --zoom F
  double Dolly = 1.0;             // --dolly F
  bool Parallel = false;          // --parallel
  double Background[3] = { 0.1, 0.1, 0.1 }; // --background R,G,B
  std::string TransferFunction;   // --tf FILE
  std::string Output = "zoo-render.png"; // --output FILE.png
  std::string EXR = "zoo-render.exr";    // --exr FILE.exr
  std::string Stats = "zoo-render.json"; // --stats FILE.json
  std::string Window = "osmesa";  // --window osmesa|x
  std::string Sort;               // --sort centroid|auto|mpvo|sxmpvo (empty: the mapper's default)
  std::string Projection = "auto"; // --projection auto|hardware|software (zoo only)
  bool ProjectionGiven = false;
  bool Overlap = true; // --overlap on|off (zoo only): the sort on its own thread
  bool OverlapGiven = false;
  bool FragmentColors = true; // --fragment-colors on|off (zoo only, hardware)
  bool FragmentColorsGiven = false;
  double Planarity = 1e-3; // --planarity T (zoo only): the decomposition's planarity tolerance
  bool PlanarityGiven = false;
  double Tolerance = 1e-6; // --tolerance T (zoo only): the software projection's error budget
  bool ToleranceGiven = false;
  int Threads = 0;                // --threads N (zoo only; 0: the hardware's concurrency)
  bool Help = false;              // --help
};

// The mapper names --mapper accepts, in the order --help lists them.
const std::vector<std::string>& ZooRenderMapperNames();

// The sort a mapper uses without --sort: centroid for vtk-pt, auto for zoo, "per-ray" for the
// ray casters (which take no --sort).
std::string ZooRenderDefaultSort(const std::string& mapper);

// Parses argv into options. Returns false with a one-line reason in `error` on a bad command line.
bool ZooParseRenderOptions(int argc, char* argv[], ZooRenderOptions& options, std::string& error);

// The --help text.
std::string ZooRenderUsage();

#endif
