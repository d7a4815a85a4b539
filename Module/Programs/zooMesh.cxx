// zoo-mesh: non-convex tetrahedral meshes of a target size for tests and scaling, made by TetGen
// (through ZooVolume::FiltersTetGen; see Documents/tetgen.md). The .vtu is written under a
// temporary name and renamed only once the mesh is complete, so a failure leaves no file behind.

#include "vtkZooNonConvexShapeSource.h"
#include "vtkZooTetGenMesher.h"

#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSTLReader.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkXMLPolyDataReader.h"
#include "vtkXMLUnstructuredGridWriter.h"
#include "vtk_jsoncpp.h"

#include "zooProgramOutputs.h"
#include "zooProgramReport.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

using zoo::Fail;

namespace
{
const char* const Usage =
  "usage: zoo-mesh (--shape torus|hollow-sphere|coil|holes | --surface FILE.vtp|FILE.stl)\n"
  "                --cells N --output FILE.vtu [--quality Q] [--stats FILE.json] [--help]\n"
  "\n"
  "Tetrahedralizes a closed surface with TetGen to about N cells (within 25%) and writes the\n"
  "mesh with the point array \"field\" (see Documents/tetgen.md).\n"
  "  --shape NAME        a built-in non-convex solid, its surface resolution chosen for N\n"
  "  --surface FILE      a closed, outward oriented surface (.vtp or .stl)\n"
  "  --cells N           the target number of tetrahedra (1 to 2^31)\n"
  "  --output FILE.vtu   the mesh (written only when complete)\n"
  "  --quality Q         TetGen's radius-edge ratio bound (default 1.5)\n"
  "  --stats FILE.json   facts of the run: cells, points, TetGen's time and peak memory\n";

bool EndsWith(const std::string& text, const std::string& suffix)
{
  return text.size() >= suffix.size() &&
    text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

double ParseNumber(const std::string& option, const char* text)
{
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(value == value))
  {
    Fail(option + " expects a number, not '" + text + "'");
  }
  return value;
}
}

int main(int argc, char* argv[])
{
  zoo::SetProgramName("zoo-mesh");
  std::string shapeName, surfaceFile, output, statsFile;
  double cells = -1.0;
  double quality = 1.5;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h")
    {
      std::cout << Usage;
      return 0;
    }
    if (arg != "--shape" && arg != "--surface" && arg != "--cells" && arg != "--output" &&
      arg != "--quality" && arg != "--stats")
    {
      Fail("unknown option '" + arg + "' (see --help)");
    }
    if (i + 1 >= argc)
    {
      Fail(arg + " expects a value");
    }
    const char* value = argv[++i];
    if (arg == "--shape")
    {
      shapeName = value;
    }
    else if (arg == "--surface")
    {
      surfaceFile = value;
    }
    else if (arg == "--cells")
    {
      cells = ParseNumber(arg, value);
      if (cells < 1.0 || cells > 2147483647.0 || cells != static_cast<double>(
                                                             static_cast<long long>(cells)))
      {
        Fail("--cells expects a whole number from 1 to 2147483647, not '" + std::string(value) +
          "'");
      }
    }
    else if (arg == "--output")
    {
      output = value;
    }
    else if (arg == "--quality")
    {
      quality = ParseNumber(arg, value);
      if (quality < 1.05 || quality > 100.0)
      {
        Fail("--quality expects a radius-edge ratio from 1.05 to 100");
      }
    }
    else
    {
      statsFile = value;
    }
  }
  if (shapeName.empty() == surfaceFile.empty())
  {
    Fail("give exactly one of --shape and --surface (see --help)");
  }
  if (cells < 0.0)
  {
    Fail("--cells is required");
  }
  if (output.empty() || !EndsWith(output, ".vtu"))
  {
    Fail("--output FILE.vtu is required");
  }

  zoo::CaptureVTKMessages();
  // Both outputs checked now, written under temporary names, renamed together at the end: a run
  // that fails (TetGen, a full disk) leaves an earlier mesh and stats as they were.
  zoo::StageOutput(output);
  if (!statsFile.empty())
  {
    zoo::StageOutput(statsFile);
  }
  zoo::ReportCrashesAs("meshing");
  const auto start = std::chrono::steady_clock::now();

  vtkSmartPointer<vtkPolyData> surface;
  bool builtIn = false;
  if (!shapeName.empty())
  {
    const int shape = vtkZooNonConvexShapeSource::GetShapeFromName(shapeName.c_str());
    if (shape < 0)
    {
      Fail("unknown shape '" + shapeName + "' (torus, hollow-sphere, coil or holes)");
    }
    vtkNew<vtkZooNonConvexShapeSource> source;
    source->SetShape(shape);
    source->SetResolutionForTargetCells(cells);
    source->Update();
    zoo::CheckVTKErrors("making the " + shapeName);
    surface = source->GetOutput();
    builtIn = true;
  }
  else
  {
    if (EndsWith(surfaceFile, ".vtp"))
    {
      vtkNew<vtkXMLPolyDataReader> reader;
      if (!reader->CanReadFile(surfaceFile.c_str()))
      {
        Fail("cannot read " + surfaceFile + " as a VTK XML poly data file");
      }
      reader->SetFileName(surfaceFile.c_str());
      reader->Update();
      zoo::CheckVTKErrors("reading " + surfaceFile);
      surface = reader->GetOutput();
    }
    else if (EndsWith(surfaceFile, ".stl"))
    {
      std::ifstream probe(surfaceFile);
      if (!probe)
      {
        Fail("cannot open " + surfaceFile);
      }
      vtkNew<vtkSTLReader> reader;
      reader->SetFileName(surfaceFile.c_str());
      reader->Update();
      zoo::CheckVTKErrors("reading " + surfaceFile);
      surface = reader->GetOutput();
    }
    else
    {
      Fail("--surface expects a .vtp or .stl file, not '" + surfaceFile + "'");
    }
  }

  vtkNew<vtkZooTetGenMesher> mesher;
  mesher->SetInputData(surface);
  mesher->SetTargetNumberOfCells(static_cast<vtkIdType>(cells));
  mesher->SetRadiusEdgeRatio(quality);
  mesher->Update();
  if (*mesher->GetLastErrorText())
  {
    Fail(std::string("cannot mesh ") + (builtIn ? "the " + shapeName : surfaceFile) + " to " +
      std::to_string(static_cast<long long>(cells)) + " cells: " + mesher->GetLastErrorText());
  }
  zoo::CheckVTKErrors("meshing");
  zoo::FlushVTKWarnings();
  vtkUnstructuredGrid* mesh = mesher->GetOutput();

  // Encoded in memory and written with every write checked: vtkXMLWriter's file output does not
  // report the last buffer's failed flush (a full disk left a truncated mesh and a success).
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(mesh);
  writer->WriteToOutputStringOn();
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  const bool encoded = writer->Write() != 0;
  const std::string bytes = writer->GetOutputString();
  if (!encoded || bytes.empty())
  {
    Fail("cannot write " + output + ": " + zoo::LastVTKError("the writer failed"));
  }
  zoo::WriteStagedText(output, bytes);
  const double total =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (!statsFile.empty())
  {
    Json::Value stats(Json::objectValue);
    if (builtIn)
    {
      stats["shape"] = shapeName;
    }
    else
    {
      stats["surface"] = surfaceFile;
    }
    stats["target_cells"] = static_cast<Json::Int64>(cells);
    stats["cells"] = static_cast<Json::Int64>(mesh->GetNumberOfCells());
    stats["points"] = static_cast<Json::Int64>(mesh->GetNumberOfPoints());
    stats["surface_triangles"] = static_cast<Json::Int64>(surface->GetNumberOfPolys());
    stats["within_target"] = mesher->GetWithinTarget();
    stats["surface_preserved"] = mesher->GetSurfacePreserved();
    stats["quality"] = quality;
    stats["tetgen_runs"] = mesher->GetTetGenRuns();
    stats["tetgen_s"] = mesher->GetTetGenSeconds();
    stats["tetgen_peak_mb"] = mesher->GetTetGenPeakMemoryMB();
    stats["peak_rss_mb"] = zoo::PeakRSSMegabytes();
    stats["total_s"] = total;
    stats["volume"] = mesher->GetEnclosedVolume();
    stats["non_convex"] = builtIn;
    stats["warnings"] = Json::Value(Json::arrayValue);
    for (const auto& w : zoo::Warnings())
    {
      stats["warnings"].append(w);
    }
    Json::StreamWriterBuilder builder;
    builder["indentation"] = "  ";
    zoo::WriteStagedText(statsFile, Json::writeString(builder, stats) + "\n");
  }
  zoo::CommitOutputs();
  std::cout << "zoo-mesh: " << mesh->GetNumberOfCells() << " tetrahedra, "
            << mesh->GetNumberOfPoints() << " points (target "
            << static_cast<long long>(cells) << "), TetGen " << mesher->GetTetGenSeconds()
            << " s, " << mesher->GetTetGenPeakMemoryMB() << " MiB; wrote " << output
            << (statsFile.empty() ? "" : ", " + statsFile) << "\n";
  return 0;
}
