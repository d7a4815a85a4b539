/**
 * @class   vtkZooTetGenMesher
 * @brief   tetrahedralizes a closed surface with TetGen to a target number of cells
 *
 * vtkZooTetGenMesher fills the solid bounded by its input, a closed, consistently oriented
 * surface (vtkPolyData polygons; one or more shells, cavities oriented inward), with a quality
 * tetrahedral mesh of about TargetNumberOfCells cells, made by TetGen 1.5 (switches
 * `pYQzq<RadiusEdgeRatio>a<max volume>`: with Y the surface is kept exactly, no point is added on
 * it; see PreserveSurface).
 *
 * The size bound is calibrated: the first run uses a maximum tetrahedron volume of
 * 3 V / TargetNumberOfCells (V the enclosed volume), the second scales it by the ratio of the
 * cells made to the target, later ones take secant steps in 1 / bound, until the count is within
 * TargetTolerance (default 25%) of the target, at most MaxIterations runs (and as many again
 * when the surface has to be refined). TetGen is deterministic, so the same input and options give
 * the same mesh.
 *
 * Cavities (shells of negative signed volume) are kept empty: each gets a TetGen hole point.
 *
 * The output has VTK_TETRA cells (positive volume in VTK's orientation), double points, and the
 * point array "field" (active scalars), the smooth function EvaluateField() of the position
 * normalized to the input's bounding box:
 *
 *   u = (x - xmin) / (xmax - xmin), v likewise for y, w for z (0 on a flat axis),
 *   field = sin(3 pi u) cos(2 pi v) + 0.5 sin(3 pi w)          (range [-1.5, 1.5]).
 *
 * Errors (vtkErrorMacro, empty output): empty input, polygons that are not simple, an open
 * surface (boundary edges), non-manifold edges, inconsistent orientation, a self-intersecting
 * surface (found by TetGen), a target count TetGen cannot reach within the tolerance (below what
 * the surface alone forces, or too large for the memory), or any other TetGen failure.
 *
 * TetGen's own time (wall clock, summed over the runs) and its peak memory (the largest rise of
 * the process's resident set during a run over its size before it, from /proc/self/status after
 * a reset of the peak) are given by GetTetGenSeconds() and GetTetGenPeakMemoryMB();
 * GetTetGenRuns() counts the runs.
 *
 * This class links TetGen (AGPL-3.0); it is in the optional module ZooVolume::FiltersTetGen.
 *
 * @sa vtkZooNonConvexShapeSource
 */
#ifndef vtkZooTetGenMesher_h
#define vtkZooTetGenMesher_h

#include "vtkUnstructuredGridAlgorithm.h"
#include "vtkZooVolumeFiltersTetGenModule.h" // For export macro

#include <string> // For the last error

class VTKZOOVOLUMEFILTERSTETGEN_EXPORT vtkZooTetGenMesher : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkZooTetGenMesher* New();
  vtkTypeMacro(vtkZooTetGenMesher, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The number of tetrahedra wanted (default 10000).
   */
  vtkSetClampMacro(TargetNumberOfCells, vtkIdType, 1, VTK_ID_MAX);
  vtkGetMacro(TargetNumberOfCells, vtkIdType);
  ///@}

  ///@{
  /**
   * The accepted relative distance of the cell count from the target (default 0.25).
   */
  vtkSetClampMacro(TargetTolerance, double, 0.0, 1.0);
  vtkGetMacro(TargetTolerance, double);
  ///@}

  ///@{
  /**
   * TetGen's quality bound, the largest radius-edge ratio of a tetrahedron (switch q, default 1.5;
   * TetGen guarantees termination above 2, in practice from about 1.1).
   */
  vtkSetClampMacro(RadiusEdgeRatio, double, 1.05, 100.0);
  vtkGetMacro(RadiusEdgeRatio, double);
  ///@}

  ///@{
  /**
   * The most TetGen runs spent on landing within the tolerance (default 4: a first guess and up
   * to three corrections).
   */
  vtkSetClampMacro(MaxIterations, int, 1, 10);
  vtkGetMacro(MaxIterations, int);
  ///@}

  ///@{
  /**
   * Keep the input surface as it is, adding no point on it (TetGen's switch Y; default on). When
   * the surface is too coarse to reach the target that way, the mesher lets TetGen refine the
   * surface triangles too (points added on them, the geometry unchanged) and says so in
   * GetSurfacePreserved(). Off, TetGen may always refine the surface.
   */
  vtkSetMacro(PreserveSurface, bool);
  vtkGetMacro(PreserveSurface, bool);
  vtkBooleanMacro(PreserveSurface, bool);
  ///@}

  ///@{
  /**
   * Statistics of the last execution: TetGen's wall-clock time in seconds (all runs), its peak
   * memory in MiB (the largest of the runs), the number of runs, the volume enclosed by the input, the maximum
   * tetrahedron volume given to the last run, whether the count is within the tolerance.
   */
  vtkGetMacro(TetGenSeconds, double);
  vtkGetMacro(TetGenPeakMemoryMB, double);
  vtkGetMacro(TetGenRuns, int);
  vtkGetMacro(EnclosedVolume, double);
  vtkGetMacro(MaxCellVolume, double);
  vtkGetMacro(WithinTarget, bool);
  vtkGetMacro(SurfacePreserved, bool);
  ///@}

  /**
   * The last error's text ("" after a success), for programs that report it themselves.
   */
  const char* GetLastErrorText() const { return this->LastErrorText.c_str(); }

  /**
   * The scalar field of the output at p, for the bounds (xmin, xmax, ymin, ymax, zmin, zmax) of
   * the input (see the class description).
   */
  static double EvaluateField(const double p[3], const double bounds[6]);

protected:
  vtkZooTetGenMesher();
  ~vtkZooTetGenMesher() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  vtkIdType TargetNumberOfCells = 10000;
  double TargetTolerance = 0.25;
  double RadiusEdgeRatio = 1.5;
  int MaxIterations = 4;
  bool PreserveSurface = true;

  double TetGenSeconds = 0.0;
  double TetGenPeakMemoryMB = 0.0;
  int TetGenRuns = 0;
  double EnclosedVolume = 0.0;
  double MaxCellVolume = 0.0;
  bool WithinTarget = false;
  bool SurfacePreserved = false;
  std::string LastErrorText;

private:
  vtkZooTetGenMesher(const vtkZooTetGenMesher&) = delete;
  void operator=(const vtkZooTetGenMesher&) = delete;

  void Fail(const std::string& message);
};

#endif
