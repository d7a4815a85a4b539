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

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace
{
int Failures = 0;

void Check(bool condition, const std::string& what)
{
  if (!condition)
  {
    ++Failures;
    std::cout << "FAILED: " << what << std::endl;
  }
}

bool Near(double a, double b, double tolerance = 1e-12)
{
  return std::abs(a - b) <= tolerance * std::max(1.0, std::abs(b));
}

// Counts the errors of one object and remembers the last message.
class ErrorCatcher : public vtkCommand
{
public:
  static ErrorCatcher* New() { return new ErrorCatcher; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    ++this->Count;
    this->Last = data ? static_cast<const char*>(data) : "";
  }
  void Reset()
  {
    this->Count = 0;
    this->Last.clear();
  }
  int Count = 0;
  std::string Last;
};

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
  Check(!ok, label + ": accepted");
  Check(catcher->Count == 1, label + ": expected one error, got " + std::to_string(catcher->Count));
  Check(catcher->Last.find(expected) != std::string::npos,
    label + ": error '" + catcher->Last + "' does not mention '" + expected + "'");
  Check(tf->GetColorNodes() == colorBefore && tf->GetOpacityNodes() == opacityBefore &&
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
  Check(tf->GetRangeMode() == vtkZooTransferFunction::RELATIVE, "default is relative");
  Check(tf->GetColorNodes().size() == 3 && tf->GetOpacityNodes().size() == 2, "default nodes");
  Check(!tf->GetUnitDistanceGiven(), "default unit distance is not 'given'");
  const double bounds[6] = { 0, 3, 0, 4, 0, 12 };
  Check(Near(vtkZooTransferFunction::DefaultUnitDistance(bounds), 13.0 / 50.0),
    "default unit distance is 1/50 of the diagonal");
  const double empty[6] = { 1, -1, 1, -1, 1, -1 };
  Check(vtkZooTransferFunction::DefaultUnitDistance(empty) == 1.0, "empty bounds give 1");

  // --- a valid string ---
  catcher->Reset();
  Check(tf->ReadJSONString(Valid), "valid JSON string accepted");
  Check(catcher->Count == 0, "no error on valid JSON");
  Check(tf->GetUnitDistance() == 0.5 && tf->GetUnitDistanceGiven(), "unit distance read");
  Check(tf->GetColorNodes().size() == 2 && tf->GetOpacityNodes().size() == 3, "node counts");

  // --- relative mapping, Apply with and without the workaround ---
  const double range[2] = { 10.0, 30.0 };
  Check(Near(tf->ToDataValue(0.25, range), 15.0), "relative 0.25 -> 15");
  {
    vtkNew<vtkVolumeProperty> property;
    tf->Apply(property, range, false);
    vtkColorTransferFunction* color = property->GetRGBTransferFunction();
    vtkPiecewiseFunction* opacity = property->GetScalarOpacity();
    Check(color->GetSize() == 2, "no workaround: 2 colour nodes");
    Check(opacity->GetSize() == 3, "3 opacity nodes");
    Check(Near(opacity->GetValue(15.0), 0.8), "opacity 0.8 at data value 15");
    Check(Near(opacity->GetValue(20.0), 0.0), "opacity 0 at data value 20");
    double node[4];
    opacity->GetNodeValue(1, node);
    Check(Near(node[0], 15.0), "second opacity node at 15");
    Check(property->GetScalarOpacityUnitDistance() == 0.5, "unit distance applied");
    Check(property->GetInterpolationType() == VTK_LINEAR_INTERPOLATION, "linear interpolation");
    Check(property->GetShade() == 0, "shading off");
    double rgb[3];
    color->GetColor(20.0, rgb);
    Check(Near(rgb[0], 0.5) && Near(rgb[2], 0.5), "colour halfway at 20");

    tf->Apply(property, range, true);
    color = property->GetRGBTransferFunction();
    // Colour nodes at 10 and 30, plus 15 and 20 from the opacity nodes (10 coincides).
    Check(color->GetSize() == 4, "workaround: 4 colour nodes, got " +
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
    Check(found15, "workaround node at 15 carries the interpolated colour");
  }
  {
    std::vector<double> b;
    tf->GetBreakpoints(range, b);
    const std::vector<double> expected = { 10.0, 15.0, 20.0, 30.0 };
    Check(b.size() == expected.size(), "4 unique breakpoints");
    for (std::size_t i = 0; i < std::min(b.size(), expected.size()); ++i)
    {
      Check(Near(b[i], expected[i]), "breakpoint " + std::to_string(i));
    }
  }

  // --- absolute mapping ---
  Check(tf->ReadJSONString(R"({"range": "absolute", "color": [[-5, 1, 1, 1], [100, 0, 0, 0]],
      "opacity": [[0, 0.1], [50, 0.2]]})"),
    "absolute accepted");
  Check(tf->GetUnitDistance() == 0.5, "a file without unit_distance keeps the previous one");
  Check(Near(tf->ToDataValue(50.0, range), 50.0), "absolute is the identity");
  {
    vtkNew<vtkVolumeProperty> property;
    tf->Apply(property, range, false);
    double node[4];
    property->GetScalarOpacity()->GetNodeValue(1, node);
    Check(Near(node[0], 50.0) && Near(node[1], 0.2), "absolute opacity node at 50");
    std::vector<double> b;
    tf->GetBreakpoints(range, b);
    Check(b.size() == 4 && Near(b.front(), -5.0) && Near(b.back(), 100.0), "absolute breakpoints");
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
  {
    // NaN cannot be written in JSON: check it through SetNodes.
    const auto before = tf->GetColorNodes();
    catcher->Reset();
    const bool ok = tf->SetNodes(vtkZooTransferFunction::RELATIVE, { { 0.0, std::nan(""), 0, 0 } },
      { { 0.0, 0.0 } });
    Check(!ok && catcher->Count == 1 && catcher->Last.find("NaN") != std::string::npos,
      "NaN colour refused: " + catcher->Last);
    Check(tf->GetColorNodes() == before, "NaN: nothing changed");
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
  Check(tf->ReadJSONFile(path.c_str()), "valid file accepted");
  Check(catcher->Count == 0 && tf->GetOpacityNodes().size() == 3, "file read");
  {
    std::ofstream out(path);
    out << "{ \"color\": [[0, 0, 0, 0]], ";
  }
  catcher->Reset();
  Check(!tf->ReadJSONFile(path.c_str()), "truncated file refused");
  Check(catcher->Last.find("not valid JSON") != std::string::npos &&
      catcher->Last.find(path) != std::string::npos,
    "truncated file: error names the file and the problem: " + catcher->Last);
  Check(tf->GetOpacityNodes().size() == 3, "truncated file: nothing changed");
  std::remove(path.c_str());
  catcher->Reset();
  Check(!tf->ReadJSONFile(path.c_str()), "missing file refused");
  Check(catcher->Last.find("cannot open") != std::string::npos, "missing file: " + catcher->Last);
  catcher->Reset();
  tf->SetUnitDistance(0.0);
  Check(catcher->Count == 1 && tf->GetUnitDistance() == 0.5, "SetUnitDistance(0) refused");

  if (Failures)
  {
    std::cout << Failures << " check(s) failed" << std::endl;
    return 1;
  }
  std::cout << "all checks passed" << std::endl;
  return 0;
}
