// zoo-render: direct volume rendering of an unstructured grid with ZooVolume's projected-cell
// mapper (--mapper zoo) or one of VTK's own unstructured volume mappers (the peers ZooVolume is
// measured against), headless through OSMesa by default.
// Writes a PNG over a background, the volume alone as float premultiplied RGBA EXR, and a JSON
// file of timings and facts. Every failure is one line "zoo-render: error: ..." and exit status 1;
// VTK's own errors are caught by an output window and turned into such a line.
//
// main() runs the stages in order: input (zooRenderInput), cells and volume for the peer
// (zooRenderPeers), window and camera, frames, outputs; messages go through zooProgramReport
// (shared with zoo-reference, as is zooMeshInput under zooRenderInput).
//
// Choices (see --help):
// - zoo takes every linear zoo cell as it is (its own decomposition splits what must be split) and
//   writes its own float image as the EXR, the float framebuffer it composites in.
// - Default mapper vtk-bunyk (exact ordering along each ray). vtk-zsweep is the only peer that
//   draws hexahedra, wedges and pyramids as they are; vtk-pt, vtk-bunyk and vtk-bunyk-ppi accept
//   tetrahedra only: any other input is first split by vtkDataSetTriangleFilter (TetrahedraOnly),
//   as ParaView does, and the stats say so.
// - Cells beyond the four linear zoo cells (quadratic and higher-order cells, pentagonal and
//   hexagonal prisms, polyhedra) are tetrahedralized for every peer, vtk-zsweep included: its
//   face list keeps the first three points of each face only, so a pentagon or a curved quadratic
//   face would be drawn as one triangle (holes). A warning says so.
// - Cell scalars are averaged to the points (vtkCellDataToPointData): the peers integrate linear
//   point fields. Vector arrays are rendered by their magnitude.
// - NaN or infinite scalars are counted and reported; they are replaced by a value one scalar range
//   below the finite minimum, where the opacity function gets a node with opacity 0 (and the colour
//   function a node, for the ray integrators), so those points are drawn transparent.
// - The images are those of the first frame; later frames are timed only.

#include "zooProgramCamera.h"
#include "zooProgramOutputs.h"
#include "zooProgramReport.h"
#include "zooRenderInput.h"
#include "zooRenderOptions.h"
#include "zooRenderPeers.h"

#include "vtkZooCellDecomposition.h"
#include "vtkZooEXRWriter.h"
#include "vtkZooOSMesaRenderWindow.h"
#include "vtkZooProjectedCellMapper.h"
#include "vtkZooRenderCapture.h"
#include "vtkZooVisibilitySort.h"

#include "vtkCamera.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkUnsignedCharArray.h"
#include "vtkProjectedTetrahedraMapper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeCollection.h"
#include "vtk_jsoncpp.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

using zoo::CheckVTKErrors;
using zoo::Fail;
using zoo::Warn;

namespace
{
// A process renders either through OSMesa or through X for its whole life, and which one is
// decided by the symbol lookup order at start-up. zoo-render is linked normally (so --window x
// works) and, for OSMesa, runs itself again once with the preload library and libOSMesa in
// LD_PRELOAD, which puts them ahead of the glvnd libraries.
// For --window x: the X display must be named and reachable. VTK's X window aborts the process
// ("bad X server connection") when it is not, so it is opened here first, through the libX11
// that VTK's OpenGL window links (looked up at run time: zoo-render itself links no X).
void CheckXDisplay()
{
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display)
  {
    Fail("--window x needs an X display (DISPLAY is not set); use --window osmesa");
  }
  void* x11 = dlopen("libX11.so.6", RTLD_NOW | RTLD_GLOBAL);
  using OpenDisplay = void* (*)(const char*);
  auto* open = x11 ? reinterpret_cast<OpenDisplay>(dlsym(x11, "XOpenDisplay")) : nullptr;
  if (!open)
  {
    Fail("--window x needs libX11, which cannot be loaded; use --window osmesa");
  }
  // Kept open for the life of the process, never closed: an X server that resets when its last
  // client leaves (Xvfb without -noreset) would refuse VTK's own connection made right after.
  static void* connection = open(display);
  if (!connection)
  {
    Fail(std::string("--window x: cannot open the X display '") + display +
      "' (no X server there, or access refused); use --window osmesa");
  }
}

void ReexecWithOSMesaFirst(char* argv[])
{
  if (vtkZooOSMesaRenderWindow::CheckEntryPoints().empty() || std::getenv("ZOO_RENDER_REEXEC"))
  {
    return; // ready, or already re-executed (then the window reports what is still wrong)
  }
  Dl_info self;
  if (!dladdr(reinterpret_cast<void*>(&vtkZooOSMesaRenderWindow::New), &self) || !self.dli_fname)
  {
    return;
  }
  std::string libraryDir = self.dli_fname;
  libraryDir = libraryDir.substr(0, libraryDir.find_last_of('/') + 1);
  std::string preload =
    libraryDir + ZOO_OSMESA_PRELOAD_NAME + std::string(":") + ZOO_OSMESA_LIBRARY;
  if (const char* previous = std::getenv("LD_PRELOAD"))
  {
    preload += std::string(":") + previous;
  }
  setenv("LD_PRELOAD", preload.c_str(), 1);
  setenv("ZOO_RENDER_REEXEC", "1", 1);
  execv("/proc/self/exe", argv);
  // execv returned: carry on; the window will say why OSMesa cannot be used.
}

std::string Join(const std::vector<std::string>& items)
{
  std::string out;
  for (const auto& item : items)
  {
    out += (out.empty() ? "" : ", ") + item;
  }
  return out;
}

double Median(std::vector<double> v)
{
  if (v.empty())
  {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string RendererString(vtkRenderWindow* window, bool osmesa)
{
  if (osmesa)
  {
    auto* w = static_cast<vtkZooOSMesaRenderWindow*>(window);
    const char* s = w->GetRendererString();
    if (s && *s)
    {
      return s;
    }
  }
  const char* report = window->ReportCapabilities();
  if (report)
  {
    std::istringstream in(report);
    std::string line;
    const std::string key = "OpenGL renderer string:";
    while (std::getline(in, line))
    {
      const auto at = line.find(key);
      if (at != std::string::npos)
      {
        std::string v = line.substr(at + key.size());
        v.erase(0, v.find_first_not_of(' '));
        return v;
      }
    }
  }
  return std::string();
}

// The window, renderer and camera the volume is drawn in.
struct ZooRenderView
{
  bool OSMesa = true;
  vtkSmartPointer<vtkRenderWindow> Window;
  vtkSmartPointer<vtkRenderer> Renderer;
};

// An OSMesa or X window over transparent black (the EXR is the volume alone), and the camera of
// --start-azimuth, --elevation, --zoom, --dolly and --parallel.
ZooRenderView BuildView(const ZooRenderOptions& options, vtkVolume* volume)
{
  ZooRenderView view;
  view.OSMesa = options.Window == "osmesa";
  if (view.OSMesa)
  {
    const std::string problem = vtkZooOSMesaRenderWindow::CheckEntryPoints();
    if (!problem.empty())
    {
      Fail("cannot render through OSMesa: " + problem);
    }
    view.Window = vtkSmartPointer<vtkZooOSMesaRenderWindow>::New();
  }
  else
  {
    view.Window = vtkSmartPointer<vtkRenderWindow>::New(); // the display: CheckXDisplay
  }
  view.Window->SetSize(options.Width, options.Height);
  view.Window->SetAlphaBitPlanes(1);
  view.Window->SetMultiSamples(0);
  view.Renderer = vtkSmartPointer<vtkRenderer>::New();
  view.Renderer->SetBackground(0.0, 0.0, 0.0);
  view.Renderer->SetBackgroundAlpha(0.0);
  view.Window->AddRenderer(view.Renderer);
  view.Renderer->AddVolume(volume);

  zoo::SetUpCamera(view.Renderer, options, volume->GetBounds());
  return view;
}

// What the frames measured, and the first frame's image.
struct ZooRenderFrames
{
  double WarmupSeconds = -1.0; // < 0: no warm-up render
  std::vector<double> Seconds;
  double FirstSeconds = 0.0;
  double MedianSeconds = 0.0; // of frames 2..N (the first frame's time if there is one frame)
  vtkNew<vtkZooRenderCapture> Capture;
  vtkImageData* Image = nullptr; // owned by Capture
  // zoo: a copy of the mapper's float image of the first frame (the EXR), and its facts then.
  vtkSmartPointer<vtkImageData> MapperImage;
  Json::Value MapperStats;
  // zoo: the mapper's own times and segments of every frame (the stats' median_* of frames 2..N).
  std::vector<double> SortSeconds, ProjectionSeconds, Segments;
  int Threads = 0;
  Json::Value Camera; // of the first frame, for reproducing the view elsewhere (e.g. ParaView)
  // The resident set before the first render (libraries, the input and what the peer prepared
  // from it) and its peak during the renders (exact where the kernel lets the high-water mark be
  // reset, else the process's peak so far): the difference is what rendering added.
  double RSSBeforeMB = -1.0;
  double RenderPeakRSSMB = -1.0;
  bool RenderPeakExact = false;
  double NonBackground = 0.0;
  std::string RendererName;
};

// One render, timed; the clipping range is reset first as the camera may have moved.
double TimedRender(const ZooRenderView& view, const std::string& mapper)
{
  view.Renderer->ResetCameraClippingRange();
  const auto start = std::chrono::steady_clock::now();
  view.Window->Render();
  const auto stop = std::chrono::steady_clock::now();
  CheckVTKErrors("rendering with " + mapper);
  return std::chrono::duration<double>(stop - start).count();
}

// zoo: keeps the first frame's float image and the mapper's facts of that frame.
void RecordZooFrame(const ZooRenderView& view, ZooRenderFrames& frames)
{
  vtkVolume* volume = vtkVolume::SafeDownCast(view.Renderer->GetVolumes()->GetItemAsObject(0));
  auto* zoo = volume ? vtkZooProjectedCellMapper::SafeDownCast(volume->GetMapper()) : nullptr;
  if (!zoo)
  {
    return;
  }
  if (zoo->GetFloatImage())
  {
    frames.MapperImage = vtkSmartPointer<vtkImageData>::New();
    frames.MapperImage->DeepCopy(zoo->GetFloatImage());
  }
  Json::Value& m = frames.MapperStats;
  m["projection"] = zoo->GetLastProjectionMode() == vtkZooProjectedCellMapper::PROJECTION_HARDWARE
    ? "hardware"
    : "software";
  static const char* asked[] = { "hardware", "software", "auto" };
  m["projection_mode"] = asked[zoo->GetProjectionMode()];
  m["threads"] = zoo->GetNumberOfThreads();
  m["overlap"] = zoo->GetOverlapSortAndProjection();
  m["fragment_colors"] = zoo->GetFragmentColors();
  m["tolerance"] = zoo->GetIntegrationTolerance();
  m["cells_drawn"] = static_cast<Json::Int64>(zoo->GetNumberOfCellsDrawn());
  m["cells_traced"] = static_cast<Json::Int64>(zoo->GetNumberOfCellsTraced());
  m["cells_convex"] = static_cast<Json::Int64>(zoo->GetNumberOfConvexCells());
  m["cells_transparent"] = static_cast<Json::Int64>(zoo->GetNumberOfTransparentCells());
  m["cells_culled"] = static_cast<Json::Int64>(zoo->GetNumberOfCulledCells());
  m["segments"] = static_cast<Json::Int64>(zoo->GetNumberOfSegments());
  m["thin_segments"] = static_cast<Json::Int64>(zoo->GetNumberOfThinSegments());
  m["decomposition_s"] = zoo->GetDecompositionSeconds();
  m["sort_s"] = zoo->GetSortSeconds();
  m["projection_s"] = zoo->GetProjectionSeconds();
  vtkZooCellDecomposition* d = zoo->GetDecomposition();
  m["decomposed_cells"] = static_cast<Json::Int64>(d->GetNumberOfOutputCells());
  m["cells_split"] = static_cast<Json::Int64>(d->GetNumberOfCellsSplit());
  m["planarity_tolerance"] = d->GetPlanarityTolerance();
  // Input cells the decomposition could not draw (degenerate, unsupported types, polyhedra it
  // could not split): rendered_cells counts the cells handed to the mapper.
  m["cells_dropped"] = static_cast<Json::Int64>(d->GetNumberOfDegenerateCellsDropped() +
    d->GetNumberOfUnsupportedCellsDropped() + d->GetNumberOfPolyhedraDropped());
  if (zoo->GetSortMode() != vtkZooProjectedCellMapper::SORT_CELL_CENTER)
  {
    vtkZooVisibilitySort* sort = zoo->GetVisibilitySort();
    m["sort_used"] = sort->GetLastSortMode() == vtkZooVisibilitySort::Sxmpvo ? "sxmpvo" : "mpvo";
    m["cells_in_cycles"] = static_cast<Json::Int64>(sort->GetNumberOfCellsInCycles());
  }
}

// zoo: the mapper's sort and projection seconds and segments of the frame just rendered.
void RecordZooTimes(const ZooRenderView& view, ZooRenderFrames& frames)
{
  vtkVolume* volume = vtkVolume::SafeDownCast(view.Renderer->GetVolumes()->GetItemAsObject(0));
  auto* zoo = volume ? vtkZooProjectedCellMapper::SafeDownCast(volume->GetMapper()) : nullptr;
  if (!zoo)
  {
    return;
  }
  frames.SortSeconds.push_back(zoo->GetSortSeconds());
  frames.ProjectionSeconds.push_back(zoo->GetProjectionSeconds());
  frames.Segments.push_back(static_cast<double>(zoo->GetNumberOfSegments()));
  frames.Threads = zoo->GetNumberOfThreads();
}

// The median of frames 2..N of a per-frame series (the first frame's value for one frame).
double MedianOfLaterFrames(const std::vector<double>& v)
{
  return v.size() > 1 ? Median(std::vector<double>(v.begin() + 1, v.end()))
                      : (v.empty() ? 0.0 : v.front());
}

// zoo: the per-frame series and their medians into the stats' zoo object. ns_per_segment is the
// projection's core time per ray segment: its wall time times its threads over the segments.
void AddZooFrameStats(const ZooRenderFrames& frames, Json::Value& m)
{
  if (frames.Segments.empty())
  {
    return;
  }
  auto series = [](const std::vector<double>& v) {
    Json::Value a(Json::arrayValue);
    for (double x : v)
    {
      a.append(x);
    }
    return a;
  };
  m["frame_sort_s"] = series(frames.SortSeconds);
  m["frame_projection_s"] = series(frames.ProjectionSeconds);
  m["frame_segments"] = series(frames.Segments);
  const double sort = MedianOfLaterFrames(frames.SortSeconds);
  const double projection = MedianOfLaterFrames(frames.ProjectionSeconds);
  const double segments = MedianOfLaterFrames(frames.Segments);
  m["median_sort_s"] = sort;
  m["median_projection_s"] = projection;
  m["median_segments"] = segments;
  m["segments_per_second"] = projection > 0.0 ? segments / projection : 0.0;
  m["ns_per_segment"] = segments > 0.0 ? 1e9 * projection * frames.Threads / segments : 0.0;
}

// The camera as the stats give it: enough to set up the same view in another program.
Json::Value CameraJson(vtkCamera* camera)
{
  auto triple = [](const double* v) {
    Json::Value a(Json::arrayValue);
    for (int i = 0; i < 3; ++i)
    {
      a.append(v[i]);
    }
    return a;
  };
  Json::Value c(Json::objectValue);
  c["position"] = triple(camera->GetPosition());
  c["focal_point"] = triple(camera->GetFocalPoint());
  c["view_up"] = triple(camera->GetViewUp());
  c["view_angle"] = camera->GetViewAngle();
  c["parallel"] = camera->GetParallelProjection() != 0;
  c["parallel_scale"] = camera->GetParallelScale();
  c["clipping_range"] = Json::Value(Json::arrayValue);
  c["clipping_range"].append(camera->GetClippingRange()[0]);
  c["clipping_range"].append(camera->GetClippingRange()[1]);
  return c;
}

// Renders --frames frames, turning the camera by --azimuth between them; captures the first.
void RenderFrames(
  const ZooRenderOptions& options, const ZooRenderView& view, ZooRenderFrames& frames)
{
  zoo::ReportCrashesAs("rendering with " + options.Mapper);
  frames.RenderPeakExact = zoo::ResetRSSHighWater();
  frames.RSSBeforeMB = zoo::CurrentRSSMegabytes();
  // VTK 9.1's vtkOpenGLProjectedTetrahedraMapper sets up its vertex attributes only once its index
  // buffer has been filled, so the first batch (the 1000 back-most tetrahedra) of its first render
  // is drawn without attributes and vanishes, in any window (a mesh of fewer cells comes out
  // blank). The peer is measured as VTK ships it, after one untimed warm-up render whose time is
  // reported as "warmup_s".
  if (options.Mapper == "vtk-pt")
  {
    frames.WarmupSeconds = TimedRender(view, options.Mapper);
    Warn("vtk-pt: one warm-up render before the first frame (VTK 9.1's first render drops the "
         "first batch of tetrahedra)");
  }
  vtkCamera* camera = view.Renderer->GetActiveCamera();
  for (int f = 0; f < options.Frames; ++f)
  {
    if (f > 0)
    {
      camera->Azimuth(options.Azimuth);
      camera->OrthogonalizeViewUp();
    }
    frames.Seconds.push_back(TimedRender(view, options.Mapper));
    RecordZooTimes(view, frames);
    if (f == 0)
    {
      RecordZooFrame(view, frames);
      frames.Camera = CameraJson(camera);
      frames.Image = frames.Capture->Capture(view.Window);
      CheckVTKErrors("reading the image back");
      if (!frames.Image)
      {
        Fail("reading the image back from the window failed");
      }
    }
  }
  frames.RenderPeakRSSMB =
    frames.RenderPeakExact ? zoo::RSSHighWaterMegabytes() : zoo::PeakRSSMegabytes();
  zoo::FlushVTKWarnings();
  frames.RendererName = RendererString(view.Window, view.OSMesa);
  frames.NonBackground = vtkZooRenderCapture::NonBackgroundFraction(frames.Image, 0.5 / 255.0);
  frames.FirstSeconds = frames.Seconds.front();
  frames.MedianSeconds = frames.Seconds.size() > 1
    ? Median(std::vector<double>(frames.Seconds.begin() + 1, frames.Seconds.end()))
    : frames.FirstSeconds;
}

// Writes the PNG over --background and the EXR (each unless its name is empty); appends the files
// written to `written`.
void WriteImages(
  const ZooRenderOptions& options, ZooRenderFrames& frames, std::vector<std::string>& written)
{
  if (!options.Output.empty())
  {
    vtkSmartPointer<vtkImageData> rgb =
      vtkZooRenderCapture::CompositeOver(frames.Image, options.Background);
    // Encoded in memory, then written with every write checked (vtkPNGWriter's own file output
    // does not report a short write).
    vtkNew<vtkPNGWriter> png;
    png->SetInputData(rgb);
    png->WriteToMemoryOn();
    png->Write();
    CheckVTKErrors("writing " + options.Output);
    vtkUnsignedCharArray* bytes = png->GetResult();
    if (png->GetErrorCode() != 0 || !bytes || bytes->GetNumberOfValues() == 0)
    {
      Fail("writing " + options.Output + " failed (the PNG encoder failed)");
    }
    zoo::WriteStagedBytes(options.Output, bytes->GetPointer(0),
      static_cast<std::size_t>(bytes->GetNumberOfValues()));
    written.push_back(options.Output);
  }
  if (!options.EXR.empty())
  {
    // zoo's own float framebuffer (the volume image before it is drawn into the 8-bit window),
    // else the window's float capture; encoded in memory, written as the PNG is.
    vtkNew<vtkZooEXRWriter> exr;
    exr->SetInputData(frames.MapperImage ? frames.MapperImage.Get() : frames.Capture->GetImage());
    exr->WriteToMemoryOn();
    exr->Write();
    vtkUnsignedCharArray* bytes = exr->GetResult();
    if (exr->GetErrorCode() != 0 || !bytes)
    {
      Fail("writing " + options.EXR + ": " + zoo::LastVTKError("failed"));
    }
    zoo::WriteStagedBytes(
      options.EXR, bytes->GetPointer(0), static_cast<std::size_t>(bytes->GetNumberOfValues()));
    written.push_back(options.EXR);
  }
}

Json::Value JsonPair(double a, double b)
{
  Json::Value pair(Json::arrayValue);
  pair.append(a);
  pair.append(b);
  return pair;
}

// Writes --stats (unless its name is empty) and appends it to `written`.
void WriteStats(const ZooRenderOptions& options, const ZooRenderInput& input,
  const ZooRenderScalars& scalars, const ZooRenderCells& cells, const ZooRenderVolume& volume,
  const ZooRenderFrames& frames, std::vector<std::string>& written)
{
  if (options.Stats.empty())
  {
    return;
  }
  Json::Value stats(Json::objectValue);
  stats["mapper"] = options.Mapper;
  stats["sort"] = options.Sort;
  if (!frames.MapperStats.isNull())
  {
    stats["zoo"] = frames.MapperStats;
    AddZooFrameStats(frames, stats["zoo"]);
  }
  stats["input"] = input.Path;
  stats["array"] = scalars.Name;
  stats["array_association"] = scalars.OnCells ? "cell" : "point";
  stats["scalar_range"] = JsonPair(scalars.Range[0], scalars.Range[1]);
  stats["input_points"] = static_cast<Json::Int64>(input.Points);
  stats["input_cells"] = static_cast<Json::Int64>(input.Cells);
  stats["rendered_cells"] = static_cast<Json::Int64>(cells.Grid->GetNumberOfCells());
  Json::Value types(Json::objectValue);
  for (const auto& tc : input.TypeCounts)
  {
    types[zoo::CellTypeName(tc.first)] = static_cast<Json::Int64>(tc.second);
  }
  stats["cell_types"] = types;
  stats["tetrahedralized"] = cells.Tetrahedralized;
  stats["non_finite_scalars"] = static_cast<Json::Int64>(scalars.NonFinite);
  stats["unit_distance"] = volume.UnitDistance;
  stats["camera"] = frames.Camera;
  stats["size"] = Json::Value(Json::arrayValue);
  stats["size"].append(options.Width);
  stats["size"].append(options.Height);
  stats["frames"] = options.Frames;
  stats["first_frame_s"] = frames.FirstSeconds;
  stats["median_frame_s"] = frames.MedianSeconds;
  if (frames.WarmupSeconds >= 0.0)
  {
    stats["warmup_s"] = frames.WarmupSeconds;
  }
  stats["frame_s"] = Json::Value(Json::arrayValue);
  for (double s : frames.Seconds)
  {
    stats["frame_s"].append(s);
  }
  stats["peak_rss_mb"] = zoo::PeakRSSMegabytes(); // the reset before the frames included
  stats["rss_before_render_mb"] = frames.RSSBeforeMB;
  stats["render_peak_rss_mb"] = frames.RenderPeakRSSMB;
  stats["render_peak_rss_exact"] = frames.RenderPeakExact;
  stats["warnings"] = Json::Value(Json::arrayValue);
  for (const auto& w : zoo::Warnings())
  {
    stats["warnings"].append(w);
  }
  stats["non_background_fraction"] = frames.NonBackground;
  stats["renderer"] = frames.RendererName;
  stats["window"] = options.Window;
  stats["output"] = options.Output;
  stats["exr"] = options.EXR;
  Json::StreamWriterBuilder builder;
  builder["indentation"] = "  ";
  zoo::WriteStagedText(options.Stats, Json::writeString(builder, stats) + "\n");
  written.push_back(options.Stats);
}
}

// zoo: its sort mode and threads. vtk-pt with ZooVolume's exact sort instead of its own
// cell-centre sort: the drop-in through vtkProjectedTetrahedraMapper::SetVisibilitySort (SXMPVO
// needs the render resolution).
void UseVisibilitySort(const ZooRenderOptions& options, const ZooRenderVolume& volume)
{
  if (auto* zoo = vtkZooProjectedCellMapper::SafeDownCast(volume.Volume->GetMapper()))
  {
    zoo->SetSortMode(options.Sort == "centroid" ? vtkZooProjectedCellMapper::SORT_CELL_CENTER
        : options.Sort == "mpvo"               ? vtkZooProjectedCellMapper::SORT_MPVO
        : options.Sort == "sxmpvo"             ? vtkZooProjectedCellMapper::SORT_SXMPVO
                                               : vtkZooProjectedCellMapper::SORT_AUTO);
    if (options.Threads > 0)
    {
      zoo->SetNumberOfThreads(options.Threads);
    }
    zoo->SetProjectionMode(options.Projection == "software"
        ? vtkZooProjectedCellMapper::PROJECTION_SOFTWARE
        : options.Projection == "hardware" ? vtkZooProjectedCellMapper::PROJECTION_HARDWARE
                                           : vtkZooProjectedCellMapper::PROJECTION_AUTO);
    zoo->SetOverlapSortAndProjection(options.Overlap);
    zoo->SetFragmentColors(options.FragmentColors);
    zoo->SetIntegrationTolerance(options.Tolerance);
    if (options.PlanarityGiven)
    {
      zoo->GetDecomposition()->SetPlanarityTolerance(options.Planarity);
    }
    return;
  }
  if (options.Mapper != "vtk-pt" || options.Sort == "centroid")
  {
    return;
  }
  vtkNew<vtkZooVisibilitySort> sort;
  sort->SetSortMode(options.Sort == "mpvo"
      ? vtkZooVisibilitySort::Mpvo
      : (options.Sort == "sxmpvo" ? vtkZooVisibilitySort::Sxmpvo : vtkZooVisibilitySort::Auto));
  sort->SetViewportSize(options.Width, options.Height);
  vtkProjectedTetrahedraMapper::SafeDownCast(volume.Volume->GetMapper())->SetVisibilitySort(sort);
}

int main(int argc, char* argv[])
{
  zoo::SetProgramName("zoo-render");
  ZooRenderOptions options;
  std::string error;
  if (!ZooParseRenderOptions(argc, argv, options, error))
  {
    Fail(error);
  }
  if (options.Help)
  {
    std::cout << ZooRenderUsage();
    return 0;
  }
  if (!options.Sort.empty() && options.Mapper != "vtk-pt" && options.Mapper != "zoo")
  {
    Fail("--sort applies to zoo and to vtk-pt, the peer that takes a vtkVisibilitySort");
  }
  if (options.Threads > 0 && options.Mapper != "zoo")
  {
    Fail("--threads applies to zoo");
  }
  if (options.ProjectionGiven && options.Mapper != "zoo")
  {
    Fail("--projection applies to zoo");
  }
  if (options.OverlapGiven && options.Mapper != "zoo")
  {
    Fail("--overlap applies to zoo");
  }
  if (options.FragmentColorsGiven && options.Mapper != "zoo")
  {
    Fail("--fragment-colors applies to zoo");
  }
  if (options.PlanarityGiven && options.Mapper != "zoo")
  {
    Fail("--planarity applies to zoo");
  }
  if (options.ToleranceGiven && options.Mapper != "zoo")
  {
    Fail("--tolerance applies to zoo");
  }
  if (options.Sort.empty())
  {
    options.Sort = ZooRenderDefaultSort(options.Mapper);
  }
  if (options.Window == "osmesa")
  {
    ReexecWithOSMesaFirst(argv);
  }
  else
  {
    CheckXDisplay();
  }
  zoo::CaptureVTKMessages();
  // Each output checked before the work, written under a temporary name, and all renamed over
  // their targets at the end: a run that fails touches none of them (zooProgramOutputs.h).
  for (const std::string* output : { &options.Output, &options.EXR, &options.Stats })
  {
    if (!output->empty())
    {
      zoo::StageOutput(*output);
    }
  }

  zoo::ReportCrashesAs("reading the input");
  const ZooRenderInput input = ZooReadRenderInput(options.Input, options.Mapper);
  ZooRenderScalars scalars = ZooChooseRenderScalars(input.Grid, options.Array);
  const ZooRenderCells cells = ZooPrepareCellsForPeer(input, scalars, options.Mapper);
  const ZooRenderVolume volume =
    ZooBuildPeerVolume(options.Mapper, options.TransferFunction, cells, scalars);
  UseVisibilitySort(options, volume);

  const ZooRenderView view = BuildView(options, volume.Volume);
  ZooRenderFrames frames;
  RenderFrames(options, view, frames);

  // A blank image fails the run, and so leaves the outputs of an earlier run as they were.
  if (frames.NonBackground <= 0.0)
  {
    Fail("the rendered image is blank (no pixel above 0.5/255): nothing of the volume was drawn "
         "with " + options.Mapper);
  }
  std::vector<std::string> written;
  WriteImages(options, frames, written);
  WriteStats(options, input, scalars, cells, volume, frames, written);
  zoo::CommitOutputs();

  const std::string files = Join(written);
  std::printf("zoo-render: %s, %lld cells (%lld rendered%s), %dx%d, %d frame%s: first %.3f s, "
              "median %.3f s; %.1f%% of pixels drawn; wrote %s\n",
    options.Mapper.c_str(), static_cast<long long>(input.Cells),
    static_cast<long long>(cells.Grid->GetNumberOfCells()),
    cells.Tetrahedralized ? ", tetrahedralized" : "", options.Width, options.Height,
    options.Frames, options.Frames == 1 ? "" : "s", frames.FirstSeconds, frames.MedianSeconds,
    100.0 * frames.NonBackground, files.empty() ? "nothing" : files.c_str());
  return 0;
}
