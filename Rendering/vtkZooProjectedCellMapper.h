/**
 * @class   vtkZooProjectedCellMapper
 * @brief   Projected-cell volume mapper for linear zoo meshes, exact order and exact integration.
 *
 * Renders any linear unstructured grid (tetrahedra, hexahedra, voxels, wedges, pyramids,
 * pentagonal and hexagonal prisms, in any mix) by projecting its cells one by one in visibility
 * order and compositing them back to front:
 *
 * 1. vtkZooCellDecomposition turns the input into convex cells with planar faces that share whole
 *    faces (kept as they are where they already are; run again only when the input changes).
 *    An input that already carries a "VisibilityOrder" field array of one id per cell (the output
 *    of vtkZooVisibilitySortFilter) is taken as it is, in that order, with no decomposition and no
 *    sort.
 * 2. vtkZooVisibilitySort orders the cells exactly (MPVO, SXMPVO for non-convex meshes; see
 *    SetSortMode); the adjacency is built once per mesh. The cell-centre order of VTK's
 *    vtkCellCenterDepthSort can be chosen for comparison.
 * 3. Hardware projection (PROJECTION_HARDWARE): per cell, the image-plane silhouette
 *    is divided into the polygons where one front face lies over one back face; at every polygon
 *    vertex the segment from the front to the back face is integrated exactly; the polygons go
 *    to OpenGL as triangle fans carrying the segment's mean colour and the polygon's front and
 *    back planes with the scalar on each; each fragment intersects its own ray with both planes
 *    and takes the exact optical depth between them (opacity exact per pixel, colour exact at the
 *    vertices), composited back to front, premultiplied, into a float framebuffer
 *    (zooCellFans.h, zooFanCompositor.h).
 *    Threads build blocks of fans; the calling thread draws them in order.
 *    Software projection (PROJECTION_SOFTWARE): the cells front to back, binned by screen tile and
 *    drawn tile by tile by NumberOfThreads threads; per cell, the pixels it covers (decided by
 *    exact edge tests shared with its neighbours) get the entry and exit of their rays through
 *    it (scalar and distance, perspective-correct), and the ray segment between them is
 *    integrated -- scalar linear along the segment, split at every node of the colour and
 *    opacity functions, each piece in closed form or by a series whose truncation stays within
 *    IntegrationTolerance (zooSegmentIntegral.h) -- and composited, premultiplied, under what
 *    lies in front, in double. It is drawn into the render window over the opaque geometry,
 *    which hides the parts of the volume behind it (the window's depth buffer is read), and
 *    kept as a float image (GetFloatImage()).
 *    PROJECTION_AUTO (the default) takes the hardware projection unless the context's OpenGL
 *    renderer runs on the CPU (Mesa's llvmpipe, softpipe or swrast, as through OSMesa;
 *    SwiftShader; Windows' GDI Generic or WARP), where the software projection is as exact and
 *    faster (BENCHMARKS.md, "The default path on the CPU").
 *
 * The transfer function is the volume property's first colour and scalar-opacity functions with
 * extinction = opacity / scalar-opacity unit distance, in world units (the volume's matrix
 * included). Functions with non-linear segments (midpoint other than 0.5 or sharpness other than
 * 0, or a colour space other than RGB) are sampled at 64 points per segment and treated as
 * piecewise linear between the samples. Point or cell scalars are chosen with the usual
 * vtkAbstractMapper scalar mode and array selection; the first component is used. A cell touching
 * a NaN or infinite scalar is transparent and counted. Cells crossing the near plane are clipped
 * at it (traced per pixel), not culled.
 *
 * @sa vtkZooCellDecomposition vtkZooVisibilitySort vtkZooVisibilitySortFilter
 * vtkUnstructuredGridVolumeMapper vtkProjectedTetrahedraMapper
 */
#ifndef vtkZooProjectedCellMapper_h
#define vtkZooProjectedCellMapper_h

#include "vtkUnstructuredGridVolumeMapper.h"
#include "vtkZooVolumeRenderingModule.h" // For export macro

#include <memory> // For std::unique_ptr

#if defined(VTK_ABI_NAMESPACE_BEGIN)
VTK_ABI_NAMESPACE_BEGIN
#endif
class vtkImageData;
class vtkRenderer;
class vtkVolume;
class vtkWindow;
#if defined(VTK_ABI_NAMESPACE_BEGIN)
VTK_ABI_NAMESPACE_END
#endif
class vtkZooCellDecomposition;
class vtkZooVisibilitySort;

class VTKZOOVOLUMERENDERING_EXPORT vtkZooProjectedCellMapper
  : public vtkUnstructuredGridVolumeMapper
{
public:
  static vtkZooProjectedCellMapper* New();
  vtkTypeMacro(vtkZooProjectedCellMapper, vtkUnstructuredGridVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow* window) override;

  enum ProjectionModes
  {
    PROJECTION_HARDWARE = 0, ///< triangle fans composited by OpenGL in a float framebuffer
    PROJECTION_SOFTWARE = 1, ///< per-pixel scan conversion and integration on the CPU
    PROJECTION_AUTO = 2      ///< hardware, unless OpenGL itself runs on the CPU (the default)
  };

  ///@{
  /**
   * How cells are projected (default PROJECTION_AUTO). When the OpenGL context cannot do the
   * hardware projection, the mapper projects in software (asked for hardware, it warns once).
   */
  vtkSetClampMacro(ProjectionMode, int, PROJECTION_HARDWARE, PROJECTION_AUTO);
  vtkGetMacro(ProjectionMode, int);
  void SetProjectionModeToHardware() { this->SetProjectionMode(PROJECTION_HARDWARE); }
  void SetProjectionModeToSoftware() { this->SetProjectionMode(PROJECTION_SOFTWARE); }
  void SetProjectionModeToAuto() { this->SetProjectionMode(PROJECTION_AUTO); }
  ///@}

  /**
   * Whether an OpenGL renderer string (GL_RENDERER) names a rasterizer that runs on the CPU, for
   * which PROJECTION_AUTO projects in software: Mesa's llvmpipe, softpipe and swrast ("Software
   * Rasterizer", "Mesa OffScreen" of the old OSMesa), SwiftShader, Windows' "GDI Generic" and
   * WARP ("Basic Render Driver"), "Apple Software Renderer"; the comparison ignores case. Empty
   * or null: false.
   */
  static bool IsCPURasterizer(const char* renderer);

  /**
   * The GL_RENDERER string of the context the mapper last rendered in (empty before the first
   * render, or without an OpenGL window).
   */
  const char* GetLastRendererString();

  /**
   * The projection the last render used (PROJECTION_HARDWARE or PROJECTION_SOFTWARE).
   */
  vtkGetMacro(LastProjectionMode, int);

  enum SortModes
  {
    SORT_AUTO = 0,       ///< exact: MPVO for a convex mesh, SXMPVO otherwise (the default)
    SORT_MPVO = 1,       ///< exact for convex meshes
    SORT_SXMPVO = 2,     ///< exact for non-convex and disconnected meshes
    SORT_CELL_CENTER = 3 ///< VTK's vtkCellCenterDepthSort, for comparisons (not exact)
  };

  ///@{
  /**
   * How the cells are ordered (default SORT_AUTO).
   */
  vtkSetClampMacro(SortMode, int, SORT_AUTO, SORT_CELL_CENTER);
  vtkGetMacro(SortMode, int);
  void SetSortModeToAuto() { this->SetSortMode(SORT_AUTO); }
  void SetSortModeToMpvo() { this->SetSortMode(SORT_MPVO); }
  void SetSortModeToSxmpvo() { this->SetSortMode(SORT_SXMPVO); }
  void SetSortModeToCellCenter() { this->SetSortMode(SORT_CELL_CENTER); }
  ///@}

  ///@{
  /**
   * Threads of the projection (default: the hardware's concurrency; at least 1).
   */
  vtkSetClampMacro(NumberOfThreads, int, 1, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /**
   * With the exact sort: run the sort's queue on a thread of its own and project each block of
   * cells as soon as the sort has made it final (default on): back to front in hardware, front
   * to back in software (the sort orders the reversed graph then, and each chunk of the
   * projection waits only for its own cells). The sort's share of the frame (GetSortSeconds) is
   * then the time before the first block plus the time the projection waited for later ones.
   */
  vtkSetMacro(OverlapSortAndProjection, bool);
  vtkGetMacro(OverlapSortAndProjection, bool);
  vtkBooleanMacro(OverlapSortAndProjection, bool);
  ///@}

  ///@{
  /**
   * Whether opaque geometry already drawn hides the volume behind it (default on): the
   * window's depth buffer is read before the cells are projected. It is not read where it can
   * hold nothing but the far plane: the renderer erases and keeps no earlier depth
   * (PreserveDepthBuffer off), draws without a render pass, and holds no other visible prop
   * that may have opaque geometry. GetLastDepthBufferRead() says whether the last render read it.
   */
  vtkSetMacro(UseDepthBuffer, bool);
  vtkGetMacro(UseDepthBuffer, bool);
  vtkBooleanMacro(UseDepthBuffer, bool);
  vtkGetMacro(LastDepthBufferRead, bool);
  ///@}

  ///@{
  /**
   * Hardware projection: each fragment integrates its own colour, splitting its segment at the
   * transfer function's nodes as the software projection does (default on; up to 64 nodes, else
   * the vertex colours are used). Off: the colour integrated at the fan vertices is interpolated
   * between them and only the opacity is exact per fragment, which is faster on a software
   * OpenGL but less accurate in large cells (BENCHMARKS.md, "Accuracy of the mapper").
   */
  vtkSetMacro(FragmentColors, bool);
  vtkGetMacro(FragmentColors, bool);
  vtkBooleanMacro(FragmentColors, bool);
  ///@}

  ///@{
  /**
   * Software projection: the largest error per channel of the premultiplied float image that
   * may be traded for speed, absolute, where the transfer function's colours are at most 1
   * (default 1e-6; larger colours scale it). Half goes to the thin-segment series, whose order
   * each row of each cell chooses so that its truncation stays below that share of each
   * segment's colour (the colours along a ray sum to at most the largest colour), half to rays
   * whose transmittance has fallen below the other share, which take no more segments (the
   * cells are composited front to back). 0: every segment by the exact integral and every ray
   * to its end. Documents/segment-integral.md gives the proof, TestZooCellRasterizer checks it.
   */
  vtkSetClampMacro(IntegrationTolerance, double, 0.0, 1.0);
  vtkGetMacro(IntegrationTolerance, double);
  ///@}

  /**
   * The decomposition filter run on the input (to set its options, or read its statistics).
   */
  vtkZooCellDecomposition* GetDecomposition();

  /**
   * The exact sort (to read its statistics: cycles, SXMPVO edges, adjacency). The mapper draws
   * from the sort's own order array: a traversal run on it from outside makes the next render
   * sort again.
   */
  vtkZooVisibilitySort* GetVisibilitySort();

  /**
   * The last render's volume image: RGBA floats, premultiplied, over a transparent black
   * background, the size of the renderer's viewport (row 0 at the bottom), or nullptr before the
   * first render. Opaque geometry is not in it, only its hiding of the volume.
   */
  vtkImageData* GetFloatImage();

  /// The warning an input without cells gets (nothing is drawn; TimeToDraw is 0).
  static const char* GetNoCellsWarning() { return "The input has no cells: nothing drawn"; }

  ///@{
  /**
   * Facts of the last render: cells projected; of them those crossing the near plane (software:
   * traced per pixel, as are cells projecting far outside the image; hardware: cut by the plane);
   * in software, of the cells scanned, the convex ones drawn by the hull of their corners and the
   * planes of their faces (tetrahedra, and other cells whose split faces bound a convex solid);
   * cells made transparent by NaN or infinite scalars; cells outside the view (or covering no
   * pixel centre, in software); ray segments integrated (software: one per pixel and cell;
   * hardware: one per fan vertex inside a silhouette); and the seconds spent decomposing (0 when
   * the decomposition was reused), sorting (0 when the order was reused: the cells, the view, the
   * volume's matrix, the viewport and the sort mode unchanged, e.g. only the transfer function
   * edited) and projecting (compositing and reading back included). Their sum is also
   * vtkAbstractMapper's TimeToDraw.
   */
  vtkGetMacro(NumberOfCellsDrawn, vtkIdType);
  vtkGetMacro(NumberOfCellsTraced, vtkIdType);
  vtkGetMacro(NumberOfConvexCells, vtkIdType); // software: of the scanned, by their hulls
  vtkGetMacro(NumberOfTransparentCells, vtkIdType);
  vtkGetMacro(NumberOfCulledCells, vtkIdType);
  vtkGetMacro(NumberOfSegments, vtkIdType);
  vtkGetMacro(NumberOfThinSegments, vtkIdType); // software: of the segments, by the thin series
  vtkGetMacro(DecompositionSeconds, double);
  vtkGetMacro(SortSeconds, double);
  vtkGetMacro(ProjectionSeconds, double);
  ///@}

protected:
  vtkZooProjectedCellMapper();
  ~vtkZooProjectedCellMapper() override;

  int ProjectionMode = PROJECTION_AUTO;
  int LastProjectionMode = PROJECTION_HARDWARE;
  int SortMode = SORT_AUTO;
  int NumberOfThreads = 1;
  bool UseDepthBuffer = true;
  bool LastDepthBufferRead = false;
  bool OverlapSortAndProjection = true;
  bool FragmentColors = true;
  double IntegrationTolerance = 1e-6;
  vtkIdType NumberOfCellsDrawn = 0;
  vtkIdType NumberOfCellsTraced = 0;
  vtkIdType NumberOfConvexCells = 0;
  vtkIdType NumberOfTransparentCells = 0;
  vtkIdType NumberOfCulledCells = 0;
  vtkIdType NumberOfSegments = 0;
  vtkIdType NumberOfThinSegments = 0;
  double DecompositionSeconds = 0.0;
  double SortSeconds = 0.0;
  double ProjectionSeconds = 0.0;

private:
  vtkZooProjectedCellMapper(const vtkZooProjectedCellMapper&) = delete;
  void operator=(const vtkZooProjectedCellMapper&) = delete;

  struct vtkInternals;
  std::unique_ptr<vtkInternals> Internals;
};

#endif
