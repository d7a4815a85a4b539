/**
 * @class   vtkZooTransferFunction
 * @brief   A piecewise-linear colour and opacity transfer function, read from JSON.
 *
 * Holds a colour function (nodes s, r, g, b) and an opacity function (nodes s, a), both
 * piecewise linear between their nodes and constant beyond the end nodes, a range mode and the
 * opacity unit distance (the length over which an opacity value of 1 means extinction 1).
 *
 * Range modes: in "relative" mode the s values lie in [0, 1] and map linearly onto the scalar
 * range given to Apply() / GetBreakpoints(); in "absolute" mode the s values are data values.
 *
 * The JSON form is
 * @code
 * { "range": "relative", "color": [[0, 0.23, 0.30, 0.75], [1, 0.71, 0.02, 0.15]],
 *   "opacity": [[0, 0], [0.5, 0.4], [1, 0]], "unit_distance": 0.05 }
 * @endcode
 * "range" defaults to "relative"; "unit_distance" may be omitted, in which case the value set with
 * SetUnitDistance() (or the default one, see SetDefault()) is kept. Node positions must be
 * strictly increasing, colour and opacity values lie in [0, 1], the unit distance is > 0 and
 * nothing may be NaN or infinite. The JSON is strict: no comments, nothing after the object, no
 * key twice, no key other than these four, at most 64 levels of nesting. "color" and "opacity"
 * are required. A file or string that breaks any of these rules is refused with
 * an error naming what is wrong, and the function held before is left unchanged.
 *
 * SetDefault() is the preset (see there). Apply() fills a vtkVolumeProperty; GetBreakpoints()
 * returns every node of both functions in data values, for integrators that split ray segments at
 * breakpoints.
 *
 * @sa vtkVolumeProperty vtkColorTransferFunction vtkPiecewiseFunction
 */

#ifndef vtkZooTransferFunction_h
#define vtkZooTransferFunction_h

#include "vtkObject.h"
#include "vtkZooVolumeRenderingModule.h" // For export macro

#include <array>  // For std::array
#include <string> // For std::string
#include <vector> // For std::vector

#if defined(VTK_ABI_NAMESPACE_BEGIN)
VTK_ABI_NAMESPACE_BEGIN
#endif
class vtkVolumeProperty;
#if defined(VTK_ABI_NAMESPACE_BEGIN)
VTK_ABI_NAMESPACE_END
#endif

class VTKZOOVOLUMERENDERING_EXPORT vtkZooTransferFunction : public vtkObject
{
public:
  static vtkZooTransferFunction* New();
  vtkTypeMacro(vtkZooTransferFunction, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum RangeModes
  {
    RELATIVE = 0, ///< node positions in [0, 1], mapped onto the data's scalar range
    ABSOLUTE = 1  ///< node positions are data values
  };

  using ColorNode = std::array<double, 4>;   ///< s, r, g, b
  using OpacityNode = std::array<double, 2>; ///< s, a

  /**
   * The preset: a cool-to-warm diverging colour map (Moreland's endpoints, blue 0.23,0.299,0.754
   * through light grey 0.865,0.865,0.865 to red 0.706,0.016,0.150) over the relative range, and
   * an opacity that rises linearly from 0.05 at s = 0 to 0.6 at s = 1 (a ramp: every part of the
   * mesh contributes, high values most), in relative mode. The unit distance is chosen by the
   * caller from the mesh (zoo-render uses 1/50 of the bounding-box diagonal, see
   * DefaultUnitDistance()); SetDefault() itself sets it to 1. With that unit distance the optical
   * depth across the mesh is between about 2.5 and 30 times the opacity: translucent but clearly
   * visible on every shared dataset.
   */
  void SetDefault();

  /**
   * The preset's unit distance for a mesh with these bounds: 1/50 of the bounding-box diagonal
   * (1 when the bounds are empty or degenerate).
   */
  static double DefaultUnitDistance(const double bounds[6]);

  ///@{
  /**
   * Reads the function from a JSON file or string. Returns false, reports an error naming what is
   * wrong and keeps the previous function when the input is missing, not JSON or not valid.
   */
  bool ReadJSONFile(const char* path);
  bool ReadJSONString(const char* text);
  ///@}

  ///@{
  /**
   * Sets the nodes directly (validated as ReadJSON* validates them). Returns false on error,
   * leaving the function unchanged.
   */
  bool SetNodes(int rangeMode, const std::vector<ColorNode>& color,
    const std::vector<OpacityNode>& opacity);
  const std::vector<ColorNode>& GetColorNodes() const { return this->Color; }
  const std::vector<OpacityNode>& GetOpacityNodes() const { return this->Opacity; }
  ///@}

  ///@{
  /**
   * Range mode: RELATIVE or ABSOLUTE.
   */
  vtkGetMacro(RangeMode, int);
  ///@}

  ///@{
  /**
   * The opacity unit distance (> 0).
   */
  void SetUnitDistance(double distance);
  vtkGetMacro(UnitDistance, double);
  ///@}

  /**
   * True when the last read (or SetNodes) set the unit distance explicitly, false after
   * SetDefault() or when the JSON had no "unit_distance".
   */
  vtkGetMacro(UnitDistanceGiven, bool);

  /**
   * Maps a node position to a data value for this scalar range (identity in absolute mode).
   */
  double ToDataValue(double s, const double scalarRange[2]) const;

  /**
   * Fills the colour and scalar-opacity functions of @a property with the nodes mapped to data
   * values, sets the unit distance, linear interpolation and no shading. With
   * @a addColorNodesAtOpacityNodes a colour node (the colour function's value there) is added at
   * every opacity node: VTK 9.1's unstructured ray integrators evaluate opacity only at colour
   * nodes, so without it they miss opacity features between colour nodes.
   */
  void Apply(vtkVolumeProperty* property, const double scalarRange[2],
    bool addColorNodesAtOpacityNodes) const;

  /**
   * All colour and opacity node positions as data values, sorted and unique.
   */
  void GetBreakpoints(const double scalarRange[2], std::vector<double>& breakpoints) const;

  /**
   * The smallest and largest node position of either function, as data values.
   */
  void GetNodeRange(const double scalarRange[2], double range[2]) const;

  /**
   * Colour (r, g, b) and opacity of the function at node position @a s (not a data value).
   */
  void EvaluateColor(double s, double rgb[3]) const;
  double EvaluateOpacity(double s) const;

protected:
  vtkZooTransferFunction();
  ~vtkZooTransferFunction() override;

private:
  vtkZooTransferFunction(const vtkZooTransferFunction&) = delete;
  void operator=(const vtkZooTransferFunction&) = delete;

  bool ParseJSON(const std::string& content, const std::string& where);
  bool Validate(int rangeMode, const std::vector<ColorNode>& color,
    const std::vector<OpacityNode>& opacity, std::string& why) const;

  int RangeMode = RELATIVE;
  double UnitDistance = 1.0;
  bool UnitDistanceGiven = false;
  std::vector<ColorNode> Color;
  std::vector<OpacityNode> Opacity;
};

#endif
