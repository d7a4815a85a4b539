// zoo-reference: the exact, independent reference renderer ZooVolume's accuracy is judged by.
// CPU, double precision, multithreaded: for every pixel the exact intersections of its ray with
// every cell (bilinear quadrilateral faces), the scalar by each cell's own interpolation, the
// segments split at transfer-function breakpoints and integrated to a stated tolerance. Same
// input, array, camera, transfer-function and output options as zoo-render (its parser), so the
// images compare pixel for pixel. The algorithm is in Module/Reference (namespace zoo); the input
// (zooMeshInput) and the reporting (zooProgramReport) are zoo-render's own code, shared.
#include "zooCellGeometry.h"
#include "zooMeshInput.h"
#include "zooProgramCamera.h"
#include "zooProgramOutputs.h"
#include "zooProgramReport.h"
#include "zooRay.h"
#include "zooReferenceRenderer.h"
#include "zooRenderOptions.h"

#include "vtkUnsignedCharArray.h"
#include "vtkZooEXRWriter.h"
#include "vtkZooTransferFunction.h"

#include "vtkCamera.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"
#include "vtk_jsoncpp.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

using zoo::CheckVTKErrors;
using zoo::Fail;
using zoo::Warn;

namespace
{
// The piecewise-linear function in data values: both functions sampled at the union of their
// nodes (they are linear between nodes, so this is exact), extinction = opacity / unit distance.
zoo::TransferFunction ToDataValues(vtkZooTransferFunction* tf, const double range[2])
{
  std::vector<double> positions;
  for (const auto& n : tf->GetColorNodes())
  {
    positions.push_back(n[0]);
  }
  for (const auto& n : tf->GetOpacityNodes())
  {
    positions.push_back(n[0]);
  }
  std::sort(positions.begin(), positions.end());
  positions.erase(std::unique(positions.begin(), positions.end()), positions.end());
  zoo::TransferFunction out;
  for (double s : positions)
  {
    const double value = tf->ToDataValue(s, range);
    if (!out.Values.empty() && !(value > out.Values.back()))
    {
      continue; // a degenerate scalar range collapses the nodes
    }
    double rgb[3];
    tf->EvaluateColor(s, rgb);
    out.Values.push_back(value);
    out.Red.push_back(rgb[0]);
    out.Green.push_back(rgb[1]);
    out.Blue.push_back(rgb[2]);
    out.Extinction.push_back(tf->EvaluateOpacity(s) / tf->GetUnitDistance());
  }
  return out;
}

std::string Usage()
{
  return "Usage: zoo-reference [options]\n"
         "The exact reference renderer: CPU, double precision, every ray intersected exactly with\n"
         "every cell (quadrilateral faces as bilinear patches), the scalar by each cell's own\n"
         "interpolation, segments split at transfer-function breakpoints and integrated to a\n"
         "tolerance. The camera, transfer function and outputs are zoo-render's.\n"
         "\n"
         "  --input FILE        .vtu or .vtk unstructured grid (default: the bundled\n"
         "                      su2_knowles_beam_mixed.vtu)\n"
         "  --array NAME        scalars, chosen as zoo-render chooses them\n"
         "  --size WxH          image size (default 256x256)\n"
         "  --start-azimuth DEG, --elevation DEG, --zoom F, --dolly F, --parallel\n"
         "                      the camera, exactly as zoo-render sets it up\n"
         "  --tf FILE           transfer function JSON (default: zoo-render's)\n"
         "  --exr FILE.exr      premultiplied float RGBA over transparent black\n"
         "                      (default zoo-reference.exr; empty: none)\n"
         "  --stats FILE.json   facts of the run (default zoo-reference.json; empty: none)\n"
         "  --tolerance T       absolute error per pixel and channel (default 1e-7)\n"
         "  --threads N         worker threads (default: the hardware's)\n"
         "  --help              this text\n"
         "Tetrahedra, hexahedra, wedges, pyramids, pentagonal and hexagonal prisms are rendered;\n"
         "other cells are counted, skipped and warned about. Cells with a NaN or infinite scalar\n"
         "are transparent. Exit status 0 on success, 1 on any error (one line:\n"
         "\"zoo-reference: error: ...\").\n";
}

bool ParsePositive(const std::string& text, double& value)
{
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || errno != 0 || !end || *end != '\0' || !std::isfinite(v) || !(v > 0.0))
  {
    return false;
  }
  value = v;
  return true;
}
}

int main(int argc, char* argv[])
{
  zoo::SetProgramName("zoo-reference");
  // zoo-render's own parser takes the shared options; ours are taken out first, and the options
  // that belong to a GPU peer or to frames are refused.
  std::vector<char*> shared = { argv[0] };
  double tolerance = 1e-7;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool sizeGiven = false, exrGiven = false, statsGiven = false;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--mapper" || arg == "--frames" || arg == "--azimuth" || arg == "--window" ||
      arg == "--output" || arg == "--background" || arg == "--sort")
    {
      Fail("option " + arg + " is zoo-render's and means nothing to zoo-reference (see --help)");
    }
    if (arg == "--help" || arg == "-h")
    {
      std::cout << Usage();
      return 0;
    }
    if (arg == "--tolerance" || arg == "--threads")
    {
      if (i + 1 >= argc)
      {
        Fail("option " + arg + " needs a value");
      }
      const std::string v = argv[++i];
      double value = 0.0;
      if (!ParsePositive(v, value) ||
        (arg == "--threads" && (value != std::floor(value) || value > 1024)))
      {
        Fail("bad " + arg + " '" + v + "': expected " +
          (arg == "--threads" ? "an integer in 1..1024" : "a number > 0"));
      }
      if (arg == "--threads")
      {
        threads = static_cast<int>(value);
      }
      else
      {
        tolerance = value;
      }
      continue;
    }
    sizeGiven = sizeGiven || arg == "--size";
    exrGiven = exrGiven || arg == "--exr";
    statsGiven = statsGiven || arg == "--stats";
    shared.push_back(argv[i]);
  }
  ZooRenderOptions options;
  std::string error;
  if (!ZooParseRenderOptions(static_cast<int>(shared.size()), shared.data(), options, error))
  {
    Fail(error);
  }
  if (!sizeGiven)
  {
    options.Width = options.Height = 256;
  }
  if (!exrGiven)
  {
    options.EXR = "zoo-reference.exr";
  }
  if (!statsGiven)
  {
    options.Stats = "zoo-reference.json";
  }

  zoo::CaptureVTKMessages();
  // Outputs checked now, written under temporary names, renamed at the end (zooProgramOutputs.h).
  for (const std::string* output : { &options.EXR, &options.Stats })
  {
    if (!output->empty())
    {
      zoo::StageOutput(*output);
    }
  }

  // --- input ---
  zoo::ReportCrashesAs("reading the input");
  const zoo::MeshInput input = zoo::ReadMeshInput(options.Input, "zoo-reference");
  zoo::StopReportingCrashes();
  vtkUnstructuredGrid* grid = input.Grid;
  vtkIdType unsupported = 0;
  std::string unsupportedTypes;
  for (const auto& tc : input.TypeCounts)
  {
    if (!zoo::IsSupportedCellType(tc.first))
    {
      unsupported += tc.second;
      unsupportedTypes += (unsupportedTypes.empty() ? "" : ", ") + std::to_string(tc.second) +
        " " + zoo::CellTypeName(tc.first);
    }
  }
  if (unsupported > 0)
  {
    Warn("skipped " + std::to_string(unsupported) + " cells zoo-reference does not integrate (" +
      unsupportedTypes + ")");
  }

  // --- scalars (non-finite ones are kept: the renderer makes the cells touching them clear) ---
  const zoo::MeshScalars scalars = zoo::ChooseScalars(grid, options.Array);
  if (scalars.NonFinite > 0)
  {
    Warn("array " + scalars.Name + " has " + std::to_string(scalars.NonFinite) +
      " NaN or infinite values: cells touching them are transparent");
  }

  // --- transfer function (zoo-render's default, unit distance from the same bounds) ---
  double bounds[6];
  grid->GetBounds(bounds);
  vtkSmartPointer<vtkZooTransferFunction> tf =
    zoo::ReadTransferFunction(options.TransferFunction, bounds);
  const zoo::TransferFunction function = ToDataValues(tf, scalars.Range);

  // --- camera: zoo-render's set-up on the same VTK objects, never rendered ---
  vtkNew<vtkRenderWindow> window;
  window->SetSize(options.Width, options.Height);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  zoo::SetUpCamera(renderer, options, bounds);
  vtkCamera* camera = renderer->GetActiveCamera();
  renderer->ResetCameraClippingRange(bounds);
  const double aspect = static_cast<double>(options.Width) / options.Height;
  vtkNew<vtkMatrix4x4> composite;
  composite->DeepCopy(camera->GetCompositeProjectionTransformMatrix(aspect, -1, 1));
  vtkNew<vtkMatrix4x4> inverse;
  vtkMatrix4x4::Invert(composite, inverse);
  double eye[3], view[3];
  camera->GetPosition(eye);
  camera->GetDirectionOfProjection(view);
  const zoo::RayCamera rays(
    inverse->GetData(), eye, view, options.Parallel, options.Width, options.Height);

  // --- render ---
  zoo::RenderSettings settings;
  settings.Tolerance = tolerance;
  settings.Threads = threads;
  const auto start = std::chrono::steady_clock::now();
  const zoo::RenderResult result =
    zoo::Render(grid, scalars.Values->GetPointer(0), function, composite->GetData(), rays, settings);
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (result.UnconvergedSegments > 0)
  {
    Warn(std::to_string(result.UnconvergedSegments) +
      " segments did not reach the tolerance within the panel limit");
  }
  if (result.InverseMapFailures > 0)
  {
    Warn(std::to_string(result.InverseMapFailures) +
      " scalar evaluations in degenerate cells did not converge (the nearest iterate was used)");
  }
  if (result.ConvergenceEstimate > tolerance)
  {
    Warn("the convergence estimate exceeds the tolerance");
  }

  // --- outputs ---
  vtkNew<vtkFloatArray> pixels;
  pixels->SetName("RGBA");
  pixels->SetNumberOfComponents(4);
  pixels->SetNumberOfTuples(static_cast<vtkIdType>(options.Width) * options.Height);
  std::copy(result.RGBA.begin(), result.RGBA.end(), pixels->GetPointer(0));
  vtkNew<vtkImageData> image;
  image->SetDimensions(options.Width, options.Height, 1);
  image->GetPointData()->SetScalars(pixels);
  // A blank image fails the run before any output is written (earlier outputs stay as they were).
  if (result.PixelsHit == 0)
  {
    Fail("the rendered image is blank: no ray met a cell");
  }
  std::string written;
  if (!options.EXR.empty())
  {
    vtkNew<vtkZooEXRWriter> writer;
    writer->SetInputData(image);
    writer->WriteToMemoryOn();
    if (!writer->Write() || !writer->GetResult())
    {
      CheckVTKErrors("writing " + options.EXR);
      Fail("writing " + options.EXR + " failed");
    }
    zoo::WriteStagedBytes(options.EXR, writer->GetResult()->GetPointer(0),
      static_cast<std::size_t>(writer->GetResult()->GetNumberOfValues()));
    written += options.EXR;
  }
  if (!options.Stats.empty())
  {
    Json::Value stats(Json::objectValue);
    stats["input"] = input.Path;
    stats["array"] = scalars.Name;
    stats["array_association"] = scalars.OnCells ? "cells" : "points";
    stats["input_cells"] = static_cast<Json::Int64>(input.Cells);
    stats["rendered_cells"] = static_cast<Json::Int64>(result.UsableCells);
    stats["skipped_cells"] = static_cast<Json::Int64>(unsupported);
    Json::Value types(Json::objectValue);
    for (const auto& tc : input.TypeCounts)
    {
      types[zoo::CellTypeName(tc.first)] = static_cast<Json::Int64>(tc.second);
    }
    stats["cell_types"] = types;
    stats["size"] = Json::Value(Json::arrayValue);
    stats["size"].append(options.Width);
    stats["size"].append(options.Height);
    stats["render_s"] = seconds;
    stats["threads"] = threads;
    stats["peak_rss_mb"] = zoo::PeakRSSMegabytes();
    stats["tolerance"] = tolerance;
    stats["convergence_estimate"] = result.ConvergenceEstimate;
    stats["segments"] = static_cast<Json::Int64>(result.Segments);
    stats["pixels_hit"] = static_cast<Json::Int64>(result.PixelsHit);
    stats["unconverged_segments"] = static_cast<Json::Int64>(result.UnconvergedSegments);
    stats["cells_behind_eye"] = static_cast<Json::Int64>(result.EverywhereCells);
    stats["non_finite_scalars"] = static_cast<Json::Int64>(scalars.NonFinite);
    stats["scalar_range"] = Json::Value(Json::arrayValue);
    stats["scalar_range"].append(scalars.Range[0]);
    stats["scalar_range"].append(scalars.Range[1]);
    stats["unit_distance"] = tf->GetUnitDistance();
    stats["warnings"] = Json::Value(Json::arrayValue);
    for (const auto& w : zoo::Warnings())
    {
      stats["warnings"].append(w);
    }
    Json::StreamWriterBuilder builder;
    builder["indentation"] = "  ";
    zoo::WriteStagedText(options.Stats, Json::writeString(builder, stats) + "\n");
    written += (written.empty() ? "" : ", ") + options.Stats;
  }
  zoo::CommitOutputs();
  std::printf("zoo-reference: %lld cells (%lld rendered), %dx%d, %.3f s on %d threads; "
              "convergence estimate %.3g (tolerance %.3g); %lld segments, %lld pixels hit; "
              "wrote %s\n",
    static_cast<long long>(input.Cells), static_cast<long long>(result.UsableCells),
    options.Width, options.Height, seconds, threads, result.ConvergenceEstimate, tolerance,
    static_cast<long long>(result.Segments), static_cast<long long>(result.PixelsHit),
    written.empty() ? "nothing" : written.c_str());
  return 0;
}
