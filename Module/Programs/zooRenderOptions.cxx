#include "zooRenderOptions.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <algorithm>
#include <sstream>

namespace
{
bool ParseDouble(const std::string& text, double& value)
{
  if (text.empty())
  {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (errno != 0 || !end || *end != '\0' || !std::isfinite(v))
  {
    return false;
  }
  value = v;
  return true;
}

// "on" or "off" for option `name` into value, else false with the error.
bool ParseOnOff(const std::string& name, const std::string& text, bool& value, std::string& error)
{
  if (text != "on" && text != "off")
  {
    error = "bad " + name + " '" + text + "': expected on or off";
    return false;
  }
  value = text == "on";
  return true;
}

bool ParseInt(const std::string& text, long minimum, long maximum, int& value)
{
  if (text.empty())
  {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (errno != 0 || !end || *end != '\0' || v < minimum || v > maximum)
  {
    return false;
  }
  value = static_cast<int>(v);
  return true;
}
}

const std::vector<std::string>& ZooRenderMapperNames()
{
  static const std::vector<std::string> names = { "zoo", "vtk-pt", "vtk-bunyk", "vtk-bunyk-ppi",
    "vtk-zsweep" };
  return names;
}

std::string ZooRenderDefaultSort(const std::string& mapper)
{
  if (mapper == "zoo")
  {
    return "auto";
  }
  return mapper == "vtk-pt" ? "centroid" : "per-ray";
}

std::string ZooRenderUsage()
{
  std::ostringstream s;
  s << "Usage: zoo-render [options]\n"
       "Direct volume rendering of an unstructured grid with ZooVolume's projected-cell mapper or\n"
       "one of VTK's own unstructured volume mappers (the peers it is measured against), headless\n"
       "through OSMesa.\n"
       "\n"
       "  --input FILE        .vtu (XML) or .vtk (legacy) unstructured grid; default: the bundled\n"
       "                      su2_knowles_beam_mixed.vtu (hexahedra, wedges, pyramids)\n"
       "  --array NAME        point or cell scalars; default: the active point scalars, else the\n"
       "                      first 1-component point array, else the active/first cell array.\n"
       "                      Cell arrays are averaged to the points; vectors use their magnitude\n"
       "  --mapper NAME       zoo            vtkZooProjectedCellMapper: any linear zoo cells,\n"
       "                                     exact sort and exact integration\n"
       "                      vtk-pt         vtkProjectedTetrahedraMapper (OpenGL)\n"
       "                      vtk-bunyk      "
       "vtkUnstructuredGridVolumeRayCastMapper, linear integrator\n"
       "                      vtk-bunyk-ppi  the same with partial pre-integration\n"
       "                      vtk-zsweep     "
       "vtkUnstructuredGridVolumeZSweepMapper, linear integrator\n"
       "                      (default vtk-bunyk: exact ordering along each ray. vtk-pt and the\n"
       "                      Bunyk mappers get tetrahedra from vtkDataSetTriangleFilter, "
       "recorded\n"
       "                      as \"tetrahedralized\" in the stats; vtk-zsweep takes hexahedra,\n"
       "                      wedges and pyramids as they are but keeps three points of "
       "each face)\n"
       "  --size WxH          image size (default 512x512)\n"
       "  --frames N          number of frames (default 1)\n"
       "  --azimuth DEG       camera azimuth step between frames (default 5)\n"
       "  --start-azimuth DEG camera azimuth before the first frame (default 30)\n"
       "  --elevation DEG     camera elevation (default 25); the camera starts from\n"
       "                      vtkRenderer::ResetCamera (looking down -z), then turns by\n"
       "                      --start-azimuth and --elevation, then --zoom and --dolly apply\n"
       "  --zoom F            camera zoom (default 1)\n"
       "  --dolly F           camera dolly (default 1; > 1 moves in, may enter the mesh)\n"
       "  --parallel          parallel projection\n"
       "  --background R,G,B  PNG background, each in [0,1] (default 0.1,0.1,0.1)\n"
       "  --tf FILE           transfer function JSON: {\"range\": \"relative\"|\"absolute\",\n"
       "                      \"color\": [[s,r,g,b],...], \"opacity\": [[s,a],...], "
       "\"unit_distance\": u};\n"
       "                      default: cool-to-warm colours, opacity ramp 0.05..0.6, unit "
       "distance\n"
       "                      1/50 of the bounding-box diagonal\n"
       "  --output FILE.png   image over the background (default zoo-render.png)\n"
       "  --exr FILE.exr      the volume alone, float premultiplied RGBA over transparent black\n"
       "                      (default zoo-render.exr)\n"
       "  --stats FILE.json   timings and facts of the run (default zoo-render.json)\n"
       "                      An empty FILE for --output, --exr or --stats skips that output.\n"
       "  --window osmesa|x   headless OSMesa (default) or an X window (needs DISPLAY)\n"
       "  --sort NAME         the visibility sort of zoo and vtk-pt: centroid (VTK's\n"
       "                      vtkCellCenterDepthSort, vtk-pt's default) or vtkZooVisibilitySort in\n"
       "                      mode auto (zoo's default), mpvo or sxmpvo\n"
       "  --projection MODE   zoo's cell projection: hardware (triangle fans composited by OpenGL\n"
       "                      in a float framebuffer), software (per-pixel, exact) or auto\n"
       "                      (default: hardware unless OpenGL runs on the CPU, as OSMesa's\n"
       "                      llvmpipe does, then software; the stats say which ran)\n"
       "  --threads N         zoo's projection threads (default: the hardware's concurrency)\n"
       "  --overlap on|off    zoo: the exact sort on its own thread, each block projected as\n"
       "                      soon as it is sorted, front to back in software (default on)\n"
       "  --fragment-colors on|off  zoo in hardware: each fragment integrates its colour over\n"
       "                      the transfer function's nodes (default on); off: the colour is\n"
       "                      interpolated between the fan vertices (faster on llvmpipe)\n"
       "  --planarity T       zoo's decomposition: a quad face is non-planar (its cell split)\n"
       "                      when its diagonals pass farther apart than T x the longer one,\n"
       "                      0 <= T <= 1 (default 1e-3, vtkZooCellDecomposition's)\n"
       "  --tolerance T       zoo in software: the largest error per channel of the float\n"
       "                      image traded for speed, 0 <= T <= 1 (default 1e-6; 0: every\n"
       "                      segment exact and every ray to its end)\n"
       "  --help              this text\n"
       "The images are those of the first frame; with --frames N > 1 the stats give the median\n"
       "of frames 2..N as median_frame_s. NaN or infinite scalars are reported and drawn\n"
       "transparent. Exit status 0 on success, 1 on any error "
       "(one line: \"zoo-render: error: ...\").\n";
  return s.str();
}

bool ZooParseRenderOptions(int argc, char* argv[], ZooRenderOptions& o, std::string& error)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    auto value = [&](std::string& out) -> bool {
      if (i + 1 >= argc)
      {
        error = "option " + arg + " needs a value";
        return false;
      }
      out = argv[++i];
      return true;
    };
    std::string v;
    if (arg == "--help" || arg == "-h")
    {
      o.Help = true;
    }
    else if (arg == "--parallel")
    {
      o.Parallel = true;
    }
    else if (arg == "--input" || arg == "--array" || arg == "--mapper" || arg == "--size" ||
      arg == "--frames" || arg == "--azimuth" || arg == "--start-azimuth" ||
      arg == "--elevation" || arg == "--zoom" || arg == "--dolly" || arg == "--background" ||
      arg == "--tf" || arg == "--output" || arg == "--exr" || arg == "--stats" ||
      arg == "--window" || arg == "--sort" || arg == "--projection" || arg == "--threads" ||
      arg == "--overlap" || arg == "--fragment-colors" || arg == "--planarity" ||
      arg == "--tolerance")
    {
      if (!value(v))
      {
        return false;
      }
      if (arg == "--input")
      {
        o.Input = v;
      }
      else if (arg == "--array")
      {
        o.Array = v;
      }
      else if (arg == "--mapper")
      {
        const auto& names = ZooRenderMapperNames();
        if (std::find(names.begin(), names.end(), v) == names.end())
        {
          std::string known;
          for (const auto& name : names)
          {
            known += (known.empty() ? "" : ", ") + name;
          }
          error = "unknown mapper '" + v + "' (known: " + known + ")";
          return false;
        }
        o.Mapper = v;
      }
      else if (arg == "--size")
      {
        const auto x = v.find('x');
        if (x == std::string::npos || !ParseInt(v.substr(0, x), 1, 16384, o.Width) ||
          !ParseInt(v.substr(x + 1), 1, 16384, o.Height))
        {
          error = "bad --size '" + v + "': expected WxH with integers in 1..16384, e.g. 512x512";
          return false;
        }
      }
      else if (arg == "--frames")
      {
        if (!ParseInt(v, 1, 100000, o.Frames))
        {
          error = "bad --frames '" + v + "': expected an integer >= 1";
          return false;
        }
      }
      else if (arg == "--azimuth" || arg == "--elevation" || arg == "--start-azimuth")
      {
        double& target = arg == "--azimuth" ? o.Azimuth
          : arg == "--elevation"            ? o.Elevation
                                            : o.StartAzimuth;
        if (!ParseDouble(v, target))
        {
          error = "bad " + arg + " '" + v + "': expected a number of degrees";
          return false;
        }
      }
      else if (arg == "--zoom" || arg == "--dolly")
      {
        double f = 0.0;
        if (!ParseDouble(v, f) || !(f > 0.0))
        {
          error = "bad " + arg + " '" + v + "': expected a number > 0";
          return false;
        }
        (arg == "--zoom" ? o.Zoom : o.Dolly) = f;
      }
      else if (arg == "--background")
      {
        double c[3];
        std::size_t start = 0;
        int n = 0;
        bool ok = true;
        while (ok && n < 3)
        {
          const auto comma = v.find(',', start);
          const std::string part =
            v.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
          ok = ParseDouble(part, c[n]) && c[n] >= 0.0 && c[n] <= 1.0;
          ++n;
          if (comma == std::string::npos)
          {
            break;
          }
          start = comma + 1;
        }
        if (!ok || n != 3 || v.find(',', start) != std::string::npos ||
          std::count(v.begin(), v.end(), ',') != 2)
        {
          error = "bad --background '" + v + "': expected R,G,B with each in [0,1]";
          return false;
        }
        for (int k = 0; k < 3; ++k)
        {
          o.Background[k] = c[k];
        }
      }
      else if (arg == "--tf")
      {
        o.TransferFunction = v;
      }
      else if (arg == "--output")
      {
        o.Output = v;
      }
      else if (arg == "--exr")
      {
        o.EXR = v;
      }
      else if (arg == "--stats")
      {
        o.Stats = v;
      }
      else if (arg == "--window")
      {
        if (v != "osmesa" && v != "x")
        {
          error = "bad --window '" + v + "': expected osmesa or x";
          return false;
        }
        o.Window = v;
      }
      else if (arg == "--sort")
      {
        if (v != "centroid" && v != "auto" && v != "mpvo" && v != "sxmpvo")
        {
          error = "bad --sort '" + v + "': expected centroid, auto, mpvo or sxmpvo";
          return false;
        }
        o.Sort = v;
      }
      else if (arg == "--projection")
      {
        if (v != "hardware" && v != "software" && v != "auto")
        {
          error = "bad --projection '" + v + "': expected auto, hardware or software";
          return false;
        }
        o.Projection = v;
        o.ProjectionGiven = true;
      }
      else if (arg == "--planarity")
      {
        if (!ParseDouble(v, o.Planarity) || !(o.Planarity >= 0.0 && o.Planarity <= 1.0))
        {
          error = "bad --planarity '" + v + "': expected a number from 0 to 1";
          return false;
        }
        o.PlanarityGiven = true;
      }
      else if (arg == "--tolerance")
      {
        if (!ParseDouble(v, o.Tolerance) || !(o.Tolerance >= 0.0 && o.Tolerance <= 1.0))
        {
          error = "bad --tolerance '" + v + "': expected a number from 0 to 1";
          return false;
        }
        o.ToleranceGiven = true;
      }
      else if (arg == "--fragment-colors")
      {
        if (!ParseOnOff(arg, v, o.FragmentColors, error))
        {
          return false;
        }
        o.FragmentColorsGiven = true;
      }
      else if (arg == "--overlap")
      {
        if (!ParseOnOff(arg, v, o.Overlap, error))
        {
          return false;
        }
        o.OverlapGiven = true;
      }
      else if (arg == "--threads")
      {
        if (!ParseInt(v, 1, 1024, o.Threads))
        {
          error = "bad --threads '" + v + "': expected an integer from 1 to 1024";
          return false;
        }
      }
    }
    else
    {
      error = "unknown option '" + arg + "' (see --help)";
      return false;
    }
  }
  return true;
}
