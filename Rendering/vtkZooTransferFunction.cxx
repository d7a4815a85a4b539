#include "vtkZooTransferFunction.h"

#include "vtkColorTransferFunction.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"
#include "vtk_jsoncpp.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <fstream>
#include <memory>
#include <sstream>

vtkStandardNewMacro(vtkZooTransferFunction);

namespace
{
bool IsFinite(double v)
{
  return std::isfinite(v);
}

// Reads an array of nodes, each an array of `width` numbers. Returns false with `why` set.
template <std::size_t N>
bool ReadNodes(const Json::Value& root, const char* key, std::vector<std::array<double, N>>& nodes,
  std::string& why)
{
  if (!root.isMember(key))
  {
    why = std::string("missing key \"") + key + "\"";
    return false;
  }
  const Json::Value& list = root[key];
  if (!list.isArray() || list.empty())
  {
    why = std::string("\"") + key + "\" must be a non-empty array of nodes";
    return false;
  }
  nodes.clear();
  for (Json::ArrayIndex i = 0; i < list.size(); ++i)
  {
    const Json::Value& node = list[i];
    if (!node.isArray() || node.size() != N)
    {
      std::ostringstream s;
      s << "\"" << key << "\" node " << i << " must be an array of " << N << " numbers";
      why = s.str();
      return false;
    }
    std::array<double, N> values;
    for (Json::ArrayIndex j = 0; j < N; ++j)
    {
      if (!node[j].isNumeric())
      {
        std::ostringstream s;
        s << "\"" << key << "\" node " << i << " entry " << j << " is not a number";
        why = s.str();
        return false;
      }
      values[j] = node[j].asDouble();
    }
    nodes.push_back(values);
  }
  return true;
}

template <std::size_t N>
double Interpolate(const std::vector<std::array<double, N>>& nodes, double s, std::size_t c)
{
  if (nodes.empty())
  {
    return 0.0;
  }
  if (s <= nodes.front()[0])
  {
    return nodes.front()[c];
  }
  if (s >= nodes.back()[0])
  {
    return nodes.back()[c];
  }
  auto it = std::upper_bound(nodes.begin(), nodes.end(), s,
    [](double v, const std::array<double, N>& n) { return v < n[0]; });
  const auto& hi = *it;
  const auto& lo = *(it - 1);
  const double t = (s - lo[0]) / (hi[0] - lo[0]);
  return lo[c] + t * (hi[c] - lo[c]);
}
}

//------------------------------------------------------------------------------
vtkZooTransferFunction::vtkZooTransferFunction()
{
  this->SetDefault();
}

//------------------------------------------------------------------------------
vtkZooTransferFunction::~vtkZooTransferFunction() = default;

//------------------------------------------------------------------------------
void vtkZooTransferFunction::SetDefault()
{
  this->RangeMode = RELATIVE;
  this->Color = { { 0.0, 0.230, 0.299, 0.754 }, { 0.5, 0.865, 0.865, 0.865 },
    { 1.0, 0.706, 0.016, 0.150 } };
  this->Opacity = { { 0.0, 0.05 }, { 1.0, 0.6 } };
  this->UnitDistance = 1.0;
  this->UnitDistanceGiven = false;
  this->Modified();
}

//------------------------------------------------------------------------------
double vtkZooTransferFunction::DefaultUnitDistance(const double bounds[6])
{
  if (!bounds || !(bounds[1] >= bounds[0]) || !(bounds[3] >= bounds[2]) ||
    !(bounds[5] >= bounds[4]))
  {
    return 1.0;
  }
  const double dx = bounds[1] - bounds[0];
  const double dy = bounds[3] - bounds[2];
  const double dz = bounds[5] - bounds[4];
  const double diagonal = std::sqrt(dx * dx + dy * dy + dz * dz);
  if (!(diagonal > 0.0) || !std::isfinite(diagonal))
  {
    return 1.0;
  }
  return diagonal / 50.0;
}

//------------------------------------------------------------------------------
void vtkZooTransferFunction::SetUnitDistance(double distance)
{
  if (!(distance > 0.0) || !std::isfinite(distance))
  {
    vtkErrorMacro("unit distance must be a finite number > 0, got " << distance);
    return;
  }
  if (this->UnitDistance != distance || !this->UnitDistanceGiven)
  {
    this->UnitDistance = distance;
    this->UnitDistanceGiven = true;
    this->Modified();
  }
}

//------------------------------------------------------------------------------
bool vtkZooTransferFunction::Validate(int rangeMode, const std::vector<ColorNode>& color,
  const std::vector<OpacityNode>& opacity, std::string& why) const
{
  if (rangeMode != RELATIVE && rangeMode != ABSOLUTE)
  {
    why = "range mode must be relative or absolute";
    return false;
  }
  if (color.empty())
  {
    why = "\"color\" has no nodes";
    return false;
  }
  if (opacity.empty())
  {
    why = "\"opacity\" has no nodes";
    return false;
  }
  auto check = [&](const char* key, std::size_t i, const double* node, std::size_t n,
                 double previous) -> bool {
    std::ostringstream s;
    for (std::size_t j = 0; j < n; ++j)
    {
      if (!IsFinite(node[j]))
      {
        s << "\"" << key << "\" node " << i << " entry " << j << " is NaN or infinite";
        why = s.str();
        return false;
      }
    }
    if (i > 0 && !(node[0] > previous))
    {
      s << "\"" << key << "\" node positions must be strictly increasing: node " << i << " at "
        << node[0] << " follows " << previous;
      why = s.str();
      return false;
    }
    if (rangeMode == RELATIVE && (node[0] < 0.0 || node[0] > 1.0))
    {
      s << "\"" << key << "\" node " << i << " position " << node[0]
        << " is outside [0, 1] (relative range)";
      why = s.str();
      return false;
    }
    for (std::size_t j = 1; j < n; ++j)
    {
      if (node[j] < 0.0 || node[j] > 1.0)
      {
        s << "\"" << key << "\" node " << i << " value " << node[j] << " is outside [0, 1]";
        why = s.str();
        return false;
      }
    }
    return true;
  };
  for (std::size_t i = 0; i < color.size(); ++i)
  {
    if (!check("color", i, color[i].data(), 4, i > 0 ? color[i - 1][0] : 0.0))
    {
      return false;
    }
  }
  for (std::size_t i = 0; i < opacity.size(); ++i)
  {
    if (!check("opacity", i, opacity[i].data(), 2, i > 0 ? opacity[i - 1][0] : 0.0))
    {
      return false;
    }
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkZooTransferFunction::SetNodes(
  int rangeMode, const std::vector<ColorNode>& color, const std::vector<OpacityNode>& opacity)
{
  std::string why;
  if (!this->Validate(rangeMode, color, opacity, why))
  {
    vtkErrorMacro("invalid transfer function: " << why);
    return false;
  }
  this->RangeMode = rangeMode;
  this->Color = color;
  this->Opacity = opacity;
  this->Modified();
  return true;
}

//------------------------------------------------------------------------------
bool vtkZooTransferFunction::ReadJSONFile(const char* path)
{
  if (!path || !*path)
  {
    vtkErrorMacro("transfer function: no file name given");
    return false;
  }
  std::ifstream in(path, std::ios::in | std::ios::binary);
  if (!in)
  {
    vtkErrorMacro("transfer function file " << path << ": cannot open (missing or unreadable)");
    return false;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return this->ParseJSON(text.str(), std::string("transfer function file ") + path);
}

//------------------------------------------------------------------------------
bool vtkZooTransferFunction::ReadJSONString(const char* text)
{
  if (!text)
  {
    vtkErrorMacro("transfer function: null JSON string");
    return false;
  }
  return this->ParseJSON(text, "transfer function");
}

//------------------------------------------------------------------------------
bool vtkZooTransferFunction::ParseJSON(const std::string& content, const std::string& where)
{
  // Strict JSON (RFC 8259): no comments, nothing after the object, no duplicate keys, no special
  // floats; and a nesting limit far above what a transfer function needs (depth 3), so that deep
  // nesting is a parse error, never a stack overflow. jsoncpp reports the limit by throwing.
  Json::CharReaderBuilder builder;
  Json::CharReaderBuilder::strictMode(&builder.settings_);
  builder["stackLimit"] = 64;
  std::unique_ptr<Json::CharReader> reader(builder.newCharReader());
  Json::Value root;
  std::string errors;
  bool parsed = false;
  try
  {
    parsed = reader->parse(content.data(), content.data() + content.size(), &root, &errors);
  }
  catch (const std::exception& e)
  {
    errors = std::string(e.what()) + " (nested more than 64 levels deep)";
  }
  if (!parsed)
  {
    std::string first = errors;
    std::replace(first.begin(), first.end(), '\n', ' ');
    while (!first.empty() && first.back() == ' ')
    {
      first.pop_back();
    }
    vtkErrorMacro(<< where << ": not valid JSON: " << first);
    return false;
  }
  int mode = RELATIVE;
  std::vector<ColorNode> color;
  std::vector<OpacityNode> opacity;
  double unit = 0.0;
  bool unitGiven = false;
  std::string why;
  auto parse = [&]() -> bool {
    if (!root.isObject())
    {
      why = "the top level must be a JSON object";
      return false;
    }
    // A misspelt key would otherwise be ignored in silence (a "unit_distnace" that never applies).
    for (const std::string& key : root.getMemberNames())
    {
      if (key != "range" && key != "color" && key != "opacity" && key != "unit_distance")
      {
        why = "unknown key \"" + key +
          "\" (the keys are \"range\", \"color\", \"opacity\" and \"unit_distance\")";
        return false;
      }
    }
    if (root.isMember("range"))
    {
      const Json::Value& r = root["range"];
      if (r.isString() && r.asString() == "relative")
      {
        mode = RELATIVE;
      }
      else if (r.isString() && r.asString() == "absolute")
      {
        mode = ABSOLUTE;
      }
      else
      {
        why = "\"range\" must be \"relative\" or \"absolute\"";
        return false;
      }
    }
    if (!ReadNodes(root, "color", color, why) || !ReadNodes(root, "opacity", opacity, why))
    {
      return false;
    }
    if (root.isMember("unit_distance"))
    {
      const Json::Value& u = root["unit_distance"];
      if (!u.isNumeric())
      {
        why = "\"unit_distance\" must be a number";
        return false;
      }
      unit = u.asDouble();
      if (!(unit > 0.0) || !std::isfinite(unit))
      {
        std::ostringstream s;
        s << "\"unit_distance\" must be a finite number > 0, got " << unit;
        why = s.str();
        return false;
      }
      unitGiven = true;
    }
    return this->Validate(mode, color, opacity, why);
  };
  if (!parse())
  {
    vtkErrorMacro(<< where << ": " << why);
    return false;
  }
  this->RangeMode = mode;
  this->Color = color;
  this->Opacity = opacity;
  if (unitGiven)
  {
    this->UnitDistance = unit;
    this->UnitDistanceGiven = true;
  }
  this->Modified();
  return true;
}

//------------------------------------------------------------------------------
double vtkZooTransferFunction::ToDataValue(double s, const double scalarRange[2]) const
{
  if (this->RangeMode == ABSOLUTE)
  {
    return s;
  }
  return scalarRange[0] + s * (scalarRange[1] - scalarRange[0]);
}

//------------------------------------------------------------------------------
void vtkZooTransferFunction::EvaluateColor(double s, double rgb[3]) const
{
  for (std::size_t c = 0; c < 3; ++c)
  {
    rgb[c] = Interpolate(this->Color, s, c + 1);
  }
}

//------------------------------------------------------------------------------
double vtkZooTransferFunction::EvaluateOpacity(double s) const
{
  return Interpolate(this->Opacity, s, 1);
}

//------------------------------------------------------------------------------
void vtkZooTransferFunction::Apply(
  vtkVolumeProperty* property, const double scalarRange[2], bool addColorNodesAtOpacityNodes) const
{
  if (!property || !scalarRange)
  {
    vtkErrorMacro("Apply: no volume property or scalar range");
    return;
  }
  double range[2] = { scalarRange[0], scalarRange[1] };
  if (this->RangeMode == RELATIVE && !(range[1] > range[0]))
  {
    // A constant field: spread the relative nodes over a tiny interval around the value so the
    // functions stay well defined (every sample then sits at the low end).
    const double w = std::max(std::abs(range[0]) * 1e-6, 1e-12);
    range[1] = range[0] + w;
  }

  vtkNew<vtkColorTransferFunction> color;
  color->SetColorSpaceToRGB();
  color->ClampingOn();
  for (const auto& n : this->Color)
  {
    color->AddRGBPoint(this->ToDataValue(n[0], range), n[1], n[2], n[3]);
  }
  if (addColorNodesAtOpacityNodes)
  {
    for (const auto& n : this->Opacity)
    {
      double rgb[3];
      this->EvaluateColor(n[0], rgb);
      // An existing node at the same place is replaced by the same value: harmless.
      color->AddRGBPoint(this->ToDataValue(n[0], range), rgb[0], rgb[1], rgb[2]);
    }
  }

  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->ClampingOn();
  for (const auto& n : this->Opacity)
  {
    opacity->AddPoint(this->ToDataValue(n[0], range), n[1]);
  }

  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(this->UnitDistance);
  property->SetInterpolationTypeToLinear();
  property->ShadeOff();
}

//------------------------------------------------------------------------------
void vtkZooTransferFunction::GetBreakpoints(
  const double scalarRange[2], std::vector<double>& breakpoints) const
{
  breakpoints.clear();
  for (const auto& n : this->Color)
  {
    breakpoints.push_back(this->ToDataValue(n[0], scalarRange));
  }
  for (const auto& n : this->Opacity)
  {
    breakpoints.push_back(this->ToDataValue(n[0], scalarRange));
  }
  std::sort(breakpoints.begin(), breakpoints.end());
  breakpoints.erase(std::unique(breakpoints.begin(), breakpoints.end()), breakpoints.end());
}

//------------------------------------------------------------------------------
void vtkZooTransferFunction::GetNodeRange(const double scalarRange[2], double range[2]) const
{
  std::vector<double> b;
  this->GetBreakpoints(scalarRange, b);
  range[0] = b.empty() ? 0.0 : b.front();
  range[1] = b.empty() ? 0.0 : b.back();
}

//------------------------------------------------------------------------------
void vtkZooTransferFunction::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "RangeMode: " << (this->RangeMode == RELATIVE ? "relative" : "absolute") << "\n";
  os << indent << "UnitDistance: " << this->UnitDistance
     << (this->UnitDistanceGiven ? "" : " (not given)") << "\n";
  os << indent << "ColorNodes: " << this->Color.size() << "\n";
  for (const auto& n : this->Color)
  {
    os << indent.GetNextIndent() << n[0] << ": " << n[1] << " " << n[2] << " " << n[3] << "\n";
  }
  os << indent << "OpacityNodes: " << this->Opacity.size() << "\n";
  for (const auto& n : this->Opacity)
  {
    os << indent.GetNextIndent() << n[0] << ": " << n[1] << "\n";
  }
}
