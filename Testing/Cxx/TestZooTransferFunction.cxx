// Unit test of vtkZooTransferFunction: JSON reading (valid and each kind of bad input, with the
// errors caught by an observer so none is printed), relative/absolute mapping onto data values,
// the colour-node workaround of Apply() and GetBreakpoints(). Keeps going after a failed check
// and reports every failure.

#include "vtkZooTransferFunction.h"

#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkTestUtilities.h"
#include "vtkVolumeProperty.h"

#include "zooTestSupport.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace
{
bool Near(double a, double b, double tolerance = 1e-12)
{
  return std::abs(a - b) <= tolerance * std::max(1.0, std::abs(b));
}

using ErrorCatcher = zootest::MessageCounter;

const char* const Valid = R"({"range": "relative",
  "color": [[0, 0, 0, 1], [1, 1, 0, 0]],
  "opacity": [[0, 0], [0.25, 0.8], [0.5, 0]],
  "unit_distance": 0.5})";

// A bad string must be refused with an error mentioning `expected`, and change nothing.
void CheckRefused(vtkZooTransferFunction* tf, ErrorCatcher* catcher, const std::string& json,
  const std::string& expected, const std::string& label)
{
  const auto colorBefore = tf->GetColorNodes();
  const auto opacityBefore = tf->GetOpacityNodes();
  const double unitBefore = tf->GetUnitDistance();
  const int modeBefore = tf->GetRangeMode();
  catcher->Reset();
  const bool ok = tf->ReadJSONString(json.c_str());
  ZOO_CHECK(!ok, label + ": accepted");
  ZOO_CHECK(catcher->Errors == 1, label + ": expected one error, got " + std::to_string(catcher->Errors));
  ZOO_CHECK(catcher->Last.find(expected) != std::string::npos,
    label + ": error '" + catcher->Last + "' does not mention '" + expected + "'");
  ZOO_CHECK(tf->GetColorNodes() == colorBefore && tf->GetOpacityNodes() == opacityBefore &&
      tf->GetUnitDistance() == unitBefore && tf->GetRangeMode() == modeBefore,
    label + ": the previous function was changed");
}
}

int TestZooTransferFunction(int argc, char* argv[])
{
  vtkNew<vtkZooTransferFunction> tf;
  vtkNew<ErrorCatcher> catcher;
  tf->AddObserver(vtkCommand::ErrorEvent, catcher);

  // --- the preset ---
  ZOO_CHECK(tf->GetRangeMode() == vtkZooTransferFunction::RELATIVE, "default is relative");
  ZOO_CHECK(tf->GetColorNodes().size() == 3 && tf->GetOpacityNodes().size() == 2, "default nodes");
  ZOO_CHECK(!tf->GetUnitDistanceGiven(), "default unit distance is not 'given'");
  const double bounds[6] = { 0, 3, 0, 4, 0, 12 };
  ZOO_CHECK(Near(vtkZooTransferFunction::DefaultUnitDistance(bounds), 13.0 / 50.0),
    "default unit distance is 1/50 of the diagonal");
  const double empty[6] = { 1, -1, 1, -1, 1, -1 };
  ZOO_CHECK(vtkZooTransferFunction::DefaultUnitDistance(empty) == 1.0, "empty bounds give 1");

  // --- a valid string ---
  catcher->Reset();
  ZOO_CHECK(tf->ReadJSONString(Valid), "valid JSON string accepted");
  ZOO_CHECK(catcher->Errors == 0, "no error on valid JSON");
  ZOO_CHECK(tf->GetUnitDistance() == 0.5 && tf->GetUnitDistanceGiven(), "unit distance read");
  ZOO_CHECK(tf->GetColorNodes().size() == 2 && tf->GetOpacityNodes().size() == 3, "node counts");

  // --- relative mapping, Apply with and without the workaround ---
  const double range[2] = { 10.0, 30.0 };
  ZOO_CHECK(Near(tf->ToDataValue(0.25, range), 15.0), "relative 0.25 -> 15");
  {
    vtkNew<vtkVolumeProperty> property;
    tf->Apply(property, range, false);
    vtkColorTransferFunction* color = property->GetRGBTransferFunction();
    vtkPiecewiseFunction* opacity = property->GetScalarOpacity();
    ZOO_CHECK(color->GetSize() == 2, "no workaround: 2 colour nodes");
    ZOO_CHECK(opacity->GetSize() == 3, "3 opacity nodes");
    ZOO_CHECK(Near(opacity->GetValue(15.0), 0.8), "opacity 0.8 at data value 15");
    ZOO_CHECK(Near(opacity->GetValue(20.0), 0.0), "opacity 0 at data value 20");
    double node[4];
    opacity->GetNodeValue(1, node);
    ZOO_CHECK(Near(node[0], 15.0), "second opacity node at 15");
    ZOO_CHECK(property->GetScalarOpacityUnitDistance() == 0.5, "unit distance applied");
    ZOO_CHECK(property->GetInterpolationType() == VTK_LINEAR_INTERPOLATION, "linear interpolation");
    ZOO_CHECK(property->GetShade() == 0, "shading off");
    double rgb[3];
    color->GetColor(20.0, rgb);
    ZOO_CHECK(Near(rgb[0], 0.5) && Near(rgb[2], 0.5), "colour halfway at 20");

    tf->Apply(property, range, true);
    color = property->GetRGBTransferFunction();
    // Colour nodes at 10 and 30, plus 15 and 20 from the opacity nodes (10 coincides).
    ZOO_CHECK(color->GetSize() == 4, "workaround: 4 colour nodes, got " +
        std::to_string(color->GetSize()));
    double cnode[6];
    bool found15 = false;
    for (int i = 0; i < color->GetSize(); ++i)
    {
      color->GetNodeValue(i, cnode);
      if (Near(cnode[0], 15.0))
      {
        found15 = Near(cnode[1], 0.25) && Near(cnode[3], 0.75);
      }
    }
    ZOO_CHECK(found15, "workaround node at 15 carries the interpolated colour");
  }
  {
    std::vector<double> b;
    tf->GetBreakpoints(range, b);
    const std::vector<double> expected = { 10.0, 15.0, 20.0, 30.0 };
    ZOO_CHECK(b.size() == expected.size(), "4 unique breakpoints");
    for (std::size_t i = 0; i < std::min(b.size(), expected.size()); ++i)
    {
      ZOO_CHECK(Near(b[i], expected[i]), "breakpoint " + std::to_string(i));
    }
  }

  // --- absolute mapping ---
  ZOO_CHECK(tf->ReadJSONString(R"({"range": "absolute", "color": [[-5, 1, 1, 1], [100, 0, 0, 0]],
      "opacity": [[0, 0.1], [50, 0.2]]})"),
    "absolute accepted");
  ZOO_CHECK(tf->GetUnitDistance() == 0.5, "a file without unit_distance keeps the previous one");
  ZOO_CHECK(Near(tf->ToDataValue(50.0, range), 50.0), "absolute is the identity");
  {
    vtkNew<vtkVolumeProperty> property;
    tf->Apply(property, range, false);
    double node[4];
    property->GetScalarOpacity()->GetNodeValue(1, node);
    ZOO_CHECK(Near(node[0], 50.0) && Near(node[1], 0.2), "absolute opacity node at 50");
    std::vector<double> b;
    tf->GetBreakpoints(range, b);
    ZOO_CHECK(b.size() == 4 && Near(b.front(), -5.0) && Near(b.back(), 100.0), "absolute breakpoints");
  }

  // --- bad inputs: each refused with a clear error, nothing changed ---
  tf->ReadJSONString(Valid);
  CheckRefused(tf, catcher, "{\"color\": [[0, 0, 0, 0]", "not valid JSON", "bad JSON");
  CheckRefused(tf, catcher, "[1, 2]", "JSON object", "not an object");
  CheckRefused(tf, catcher, R"({"opacity": [[0, 0]]})", "missing key \"color\"", "no color");
  CheckRefused(tf, catcher, R"({"color": [[0, 0, 0, 0]]})", "missing key \"opacity\"",
    "no opacity");
  CheckRefused(tf, catcher, R"({"color": [], "opacity": [[0, 0]]})", "non-empty array",
    "empty color");
  CheckRefused(tf, catcher, R"({"color": [[0, 0, 0]], "opacity": [[0, 0]]})",
    "array of 4 numbers", "short colour node");
  CheckRefused(tf, catcher, R"({"color": [[0, 0, "x", 0]], "opacity": [[0, 0]]})",
    "not a number", "string in a node");
  CheckRefused(tf, catcher, R"({"color": [[0, 0, 0, 0], [0, 1, 1, 1]], "opacity": [[0, 0]]})",
    "strictly increasing", "repeated colour position");
  CheckRefused(tf, catcher, R"({"color": [[0, 0, 0, 0]], "opacity": [[0.5, 0], [0.2, 1]]})",
    "strictly increasing", "decreasing opacity position");
  CheckRefused(tf, catcher, R"({"color": [[0, 1.5, 0, 0]], "opacity": [[0, 0]]})",
    "outside [0, 1]", "colour above 1");
  CheckRefused(tf, catcher, R"({"color": [[0, 0, 0, 0]], "opacity": [[0, -0.1]]})",
    "outside [0, 1]", "negative opacity");
  CheckRefused(tf, catcher, R"({"color": [[0, 0, 0, 0]], "opacity": [[2, 0]]})",
    "outside [0, 1] (relative", "relative position above 1");
  CheckRefused(tf, catcher, R"({"range": "log", "color": [[0, 0, 0, 0]], "opacity": [[0, 0]]})",
    "\"range\"", "unknown range mode");
  CheckRefused(tf, catcher,
    R"({"color": [[0, 0, 0, 0]], "opacity": [[0, 0]], "unit_distance": 0})", "unit_distance",
    "zero unit distance");
  CheckRefused(tf, catcher,
    R"({"color": [[0, 0, 0, 0]], "opacity": [[0, 0]], "unit_distance": -2})", "unit_distance",
    "negative unit distance");
  CheckRefused(tf, catcher,
    R"({"color": [[0, 0, 0, 0]], "opacity": [[0, 0]], "unit_distance": "far"})",
    "unit_distance", "unit distance not a number");
  CheckRefused(tf, catcher, R"({"range": "absolute", "color": [[1e999, 0, 0, 0]],
      "opacity": [[0, 0]]})",
    "is not a number", "overflowing number (jsoncpp refuses it)");
  // Strict JSON: each of these was accepted (or, nested deep, aborted the process) before.
  const std::string minimal = R"({"color": [[0, 0, 0, 0]], "opacity": [[0, 0]]})";
  CheckRefused(tf, catcher, minimal + " x", "not valid JSON", "trailing garbage");
  CheckRefused(tf, catcher, minimal + minimal, "not valid JSON", "two objects");
  CheckRefused(tf, catcher, "// a comment\n" + minimal, "not valid JSON", "comment");
  CheckRefused(tf, catcher,
    R"({"color": [[0, 0, 0, 0]], "opacity": [[0, 0]], "opacity": [[0, 1]]})", "not valid JSON",
    "duplicate key");
  CheckRefused(tf, catcher,
    R"({"color": [[0, 0, 0, 0]], "opacity": [[0, 0]], "unit_distnace": 2})",
    "unknown key \"unit_distnace\"", "misspelt key");
  CheckRefused(tf, catcher, R"({"color": [[0, 0, 0, 0]], "opacity": [[0, NaN]]})",
    "not valid JSON", "NaN literal");
  CheckRefused(tf, catcher, "", "not valid JSON", "empty string");
  for (const int depth : { 65, 1500, 100000 })
  {
    const std::string deep = std::string(depth, '[') + std::string(depth, ']');
    CheckRefused(tf, catcher, deep, "nested more than 64 levels", "nested " + std::to_string(depth));
    CheckRefused(tf, catcher, R"({"color": )" + deep + R"(, "opacity": [[0, 0]]})",
      "nested more than 64 levels", "nested colour " + std::to_string(depth));
  }
  {
    // NaN cannot be written in JSON: check it through SetNodes.
    const auto before = tf->GetColorNodes();
    catcher->Reset();
    const bool ok = tf->SetNodes(vtkZooTransferFunction::RELATIVE, { { 0.0, std::nan(""), 0, 0 } },
      { { 0.0, 0.0 } });
    ZOO_CHECK(!ok && catcher->Errors == 1 && catcher->Last.find("NaN") != std::string::npos,
      "NaN colour refused: " + catcher->Last);
    ZOO_CHECK(tf->GetColorNodes() == before, "NaN: nothing changed");
  }

  // --- files ---
  const char* tempDir =
    vtkTestUtilities::GetArgOrEnvOrDefault("-T", argc, argv, "VTK_TEMP_DIR", "Testing/Temporary");
  const std::string path = std::string(tempDir) + "/TestZooTransferFunction.json";
  delete[] tempDir;
  {
    std::ofstream out(path);
    out << Valid;
  }
  tf->SetDefault();
  catcher->Reset();
  ZOO_CHECK(tf->ReadJSONFile(path.c_str()), "valid file accepted");
  ZOO_CHECK(catcher->Errors == 0 && tf->GetOpacityNodes().size() == 3, "file read");
  {
    std::ofstream out(path);
    out << "{ \"color\": [[0, 0, 0, 0]], ";
  }
  catcher->Reset();
  ZOO_CHECK(!tf->ReadJSONFile(path.c_str()), "truncated file refused");
  ZOO_CHECK(catcher->Last.find("not valid JSON") != std::string::npos &&
      catcher->Last.find(path) != std::string::npos,
    "truncated file: error names the file and the problem: " + catcher->Last);
  ZOO_CHECK(tf->GetOpacityNodes().size() == 3, "truncated file: nothing changed");
  std::remove(path.c_str());
  catcher->Reset();
  ZOO_CHECK(!tf->ReadJSONFile(path.c_str()), "missing file refused");
  ZOO_CHECK(catcher->Last.find("cannot open") != std::string::npos, "missing file: " + catcher->Last);
  catcher->Reset();
  tf->SetUnitDistance(0.0);
  ZOO_CHECK(catcher->Errors == 1 && tf->GetUnitDistance() == 0.5, "SetUnitDistance(0) refused");

  if (zootest::Failures())
  {
    std::cout << zootest::Failures() << " check(s) failed" << std::endl;
    return 1;
  }
  std::cout << "all checks passed" << std::endl;
  return 0;
}
