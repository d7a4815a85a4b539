#include "vtkZooProjectedCellMapper.h"

#include "zooCellArrays.h"
#include "zooCellFans.h"
#include "zooCellRasterizer.h"
#include "zooFanCompositor.h"
#include "zooMeshCheck.h"
#include "zooSegmentIntegral.h"

#include "vtkZooCellDecomposition.h"
#include "vtkZooVisibilitySort.h"

#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkCellCenterDepthSort.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRayCastImageDisplayHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPropCollection.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkTypeInt64Array.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace
{
double SecondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Samples per segment of a transfer function whose segments are not linear.
constexpr int NonLinearSamples = 64;

// Whether the window's depth buffer can hold anything but the cleared far value where the volume
// is drawn: when the renderer keeps what was drawn before it (PreserveDepthBuffer, or no erase),
// draws through a render pass (which may bring depth of its own), or holds another visible prop
// that may have opaque geometry (vtkProp's own answer is yes: other volumes and 2D actors count).
// Otherwise reading it (a full-viewport glReadPixels, a few milliseconds on a CPU rasterizer)
// would only find the far plane.
bool DepthMayHoldGeometry(vtkRenderer* ren, vtkProp* self)
{
  vtkRenderWindow* window = ren->GetRenderWindow();
  if (ren->GetPreserveDepthBuffer() || !ren->GetErase() || !window->GetErase() || ren->GetPass())
  {
    return true;
  }
  vtkPropCollection* props = ren->GetViewProps();
  vtkCollectionSimpleIterator it;
  props->InitTraversal(it);
  while (vtkProp* prop = props->GetNextProp(it))
  {
    if (prop != self && prop->GetVisibility() && prop->HasOpaqueGeometry())
    {
      return true;
    }
  }
  return false;
}
}

struct vtkZooProjectedCellMapper::vtkInternals
{
  vtkNew<vtkZooCellDecomposition> Decomposition;
  vtkNew<vtkZooVisibilitySort> Sort;
  vtkNew<vtkCellCenterDepthSort> CenterSort;
  vtkSmartPointer<vtkOpenGLRayCastImageDisplayHelper> Display;
  zoo::FanCompositor Compositor;
  bool WarnedNoHardware = false;
  // The GL_RENDERER string of the window last rendered in (PROJECTION_AUTO decides by it), read
  // once per window.
  vtkRenderWindow* RendererOf = nullptr;
  std::string Renderer;
  bool RendererIsCPU = false; // IsCPURasterizer(Renderer), with it

  // The cells drawn (the decomposition's output, or a presorted input) and what was derived
  // from them, with the times they were derived at.
  vtkUnstructuredGrid* Cells = nullptr;
  bool Presorted = false;
  vtkMTimeType TopologyTime = 0;
  vtkUnstructuredGrid* TopologyOf = nullptr;
  std::vector<vtkIdType> Offsets, Connectivity; // copies, when the grid's ids are not vtkIdType
  const vtkIdType* OffsetsAt = nullptr;          // what the projection reads
  const vtkIdType* ConnectivityAt = nullptr;
  std::string TopologyProblem;                   // what is wrong with a presorted input's cells
  vtkMTimeType PointsTime = 0;
  std::vector<double> WorldPoints;
  std::vector<unsigned char> Convex; // zoo::MarkConvexCells of the world points, with them
  vtkMTimeType ScalarsTime = 0;
  vtkDataArray* ScalarsOf = nullptr;
  std::vector<double> Scalars;
  bool CellScalars = false;
  vtkMTimeType PropertyTime = 0;
  vtkVolumeProperty* PropertyOf = nullptr;
  zoo::LinearTransferFunction TransferFunction;
  unsigned long TransferFunctionVersion = 0; // counts the rebuilds of TransferFunction

  // The order the projection reads, OrderAt[0 .. OrderCount): the exact sort's own array
  // (vtkZooVisibilitySort::GetOrder, valid until its next traversal, which only a new order
  // starts), not a copy of it; for the centre sort and a presorted input, OwnOrder.
  std::vector<vtkIdType> OwnOrder;
  const vtkIdType* OrderAt = nullptr;
  vtkIdType OrderCount = 0;
  // The exact sort's order array's MTime when OrderAt was taken from it (0: OwnOrder's): a
  // traversal from elsewhere (GetVisibilitySort) that makes a new order changes it.
  vtkMTimeType ExactOrderTime = 0;
  bool OrderFrontToBack = false; // the order is the exact sort's front to back (software)
  // A sort still running in the background (OverlapSortAndProjection): the projection takes its
  // blocks through EnsureOrder as it reaches them; WaitedSeconds counts the time it waited.
  vtkZooVisibilitySort* PendingSort = nullptr;
  double WaitedSeconds = 0.0;
  // Makes OrderCount at least `count` (all that remain when count exceeds them): the blocks the
  // background sort hands out are the consecutive pieces of OrderAt.
  void EnsureOrder(vtkIdType count)
  {
    if (!this->PendingSort || this->OrderCount >= count)
    {
      return;
    }
    const auto start = std::chrono::steady_clock::now();
    while (this->OrderCount < count)
    {
      vtkIdTypeArray* block = this->PendingSort->GetNextCells();
      if (!block)
      {
        this->PendingSort = nullptr;
        break;
      }
      this->OrderCount += block->GetNumberOfTuples();
    }
    this->WaitedSeconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  void FinishOrder() { this->EnsureOrder(std::numeric_limits<vtkIdType>::max()); }
  // What the order was made for.
  struct OrderKey
  {
    vtkUnstructuredGrid* Cells = nullptr;
    vtkMTimeType CellsTime = 0;
    double View[16] = {};
    double Model[16] = {};
    int Width = 0;
    int Height = 0;
    int SortMode = -1;
    // Equal up to rounding: re-deriving the camera's matrices (after a clipping-range reset,
    // say) changes their last bits, not the view.
    bool operator==(const OrderKey& o) const
    {
      auto same = [](const double* a, const double* b) {
        for (int k = 0; k < 16; ++k)
        {
          if (std::fabs(a[k] - b[k]) > 1e-12 * (std::fabs(a[k]) + std::fabs(b[k])))
          {
            return false;
          }
        }
        return true;
      };
      return Cells == o.Cells && CellsTime == o.CellsTime && Width == o.Width &&
        Height == o.Height && SortMode == o.SortMode && same(View, o.View) &&
        same(Model, o.Model);
    }
  };
  OrderKey LastOrderKey;
  zoo::ImageBuffer<double> Image;
  zoo::ImageBuffer<unsigned short> DisplayImage;
  zoo::ImageBuffer<float> Depth; // the window's depth over the viewport, when read
  // The pixels the last render wrote into FloatImage and DisplayImage (x0, x1, y0, y1, inclusive;
  // empty when x1 < x0): zero elsewhere, so only they are cleared for the next render.
  int WrittenRegion[4] = { 0, -1, 0, -1 };
  zoo::RasterWorkspace Workspace; // the software projection's per-pixel planes, reused
  vtkNew<vtkImageData> FloatImage;
  bool HaveImage = false;

  zoo::FanStatistics ProjectHardware(vtkZooProjectedCellMapper* self, vtkRenderer* ren,
    const zoo::RasterMesh& mesh, const zoo::RasterView& view, int threads,
    const zoo::FanSettings& settings);
};

// Hardware projection: blocks of cells, in order; `threads` of them are built at once, then drawn
// in order by the calling thread (the one holding the OpenGL context).
zoo::FanStatistics vtkZooProjectedCellMapper::vtkInternals::ProjectHardware(
  vtkZooProjectedCellMapper* self, vtkRenderer* ren, const zoo::RasterMesh& mesh,
  const zoo::RasterView& view, int threads, const zoo::FanSettings& settings)
{
  vtkInternals& in = *this;
  std::vector<zoo::ProjectedPoint> projected;
  zoo::ProjectPoints(mesh, view, threads, projected);
  // A block per thread and round; as large as the background sort's steps, so that each round
  // can start as soon as the sort has made one more step final.
  const vtkIdType blockCells = vtkZooVisibilitySort::BACKGROUND_BLOCK_CELLS;
  // The whole order, or (a sort in the background) the cells it will hand out.
  const vtkIdType n = in.PendingSort ? mesh.NumberOfCells : in.OrderCount;
  std::vector<std::vector<zoo::FanVertex>> blocks(threads);
  std::vector<zoo::FanStatistics> stats(threads);
  vtkRenderWindow* window = ren->GetRenderWindow();
  for (vtkIdType start = 0; start < n; start += blockCells * threads)
  {
    in.EnsureOrder(std::min(n, start + blockCells * threads));
    const vtkIdType available = in.OrderCount;
    auto build = [&](int t) {
      const vtkIdType begin = std::min(available, start + t * blockCells);
      const vtkIdType end = std::min(available, begin + blockCells);
      blocks[t].clear();
      zoo::BuildCellFans(mesh, projected, in.TransferFunction, view, settings, in.OrderAt,
        begin, end, blocks[t], stats[t]);
    };
    zoo::ParallelFor(threads, build);
    for (int t = 0; t < threads; ++t)
    {
      in.Compositor.Draw(blocks[t]);
    }
    double fraction = static_cast<double>(std::min(n, start + blockCells * threads)) / n;
    self->InvokeEvent(vtkCommand::VolumeMapperRenderProgressEvent, &fraction);
    if (window && window->CheckAbortStatus())
    {
      break;
    }
  }
  in.Compositor.End(in.Image);
  zoo::FanStatistics total;
  for (const auto& s : stats)
  {
    total.Add(s);
  }
  return total;
}

vtkStandardNewMacro(vtkZooProjectedCellMapper);

vtkZooProjectedCellMapper::vtkZooProjectedCellMapper()
  : Internals(new vtkInternals)
{
  this->NumberOfThreads = std::max(1u, std::thread::hardware_concurrency());
}

vtkZooProjectedCellMapper::~vtkZooProjectedCellMapper() = default;

vtkZooCellDecomposition* vtkZooProjectedCellMapper::GetDecomposition()
{
  return this->Internals->Decomposition;
}

vtkZooVisibilitySort* vtkZooProjectedCellMapper::GetVisibilitySort()
{
  return this->Internals->Sort;
}

vtkImageData* vtkZooProjectedCellMapper::GetFloatImage()
{
  return this->Internals->HaveImage ? this->Internals->FloatImage.Get() : nullptr;
}

bool vtkZooProjectedCellMapper::IsCPURasterizer(const char* renderer)
{
  if (!renderer)
  {
    return false;
  }
  std::string lower(renderer);
  std::transform(lower.begin(), lower.end(), lower.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* name :
    { "llvmpipe", "softpipe", "software rasterizer", "swiftshader", "gdi generic",
      "basic render driver", "apple software renderer", "mesa offscreen" })
  {
    if (lower.find(name) != std::string::npos)
    {
      return true;
    }
  }
  return false;
}

const char* vtkZooProjectedCellMapper::GetLastRendererString()
{
  return this->Internals->Renderer.c_str();
}

void vtkZooProjectedCellMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  if (window == this->Internals->RendererOf)
  {
    this->Internals->RendererOf = nullptr; // read again: the next context may differ
  }
  this->Internals->Compositor.ReleaseGraphicsResources(window);
  if (this->Internals->Display)
  {
    this->Internals->Display->ReleaseGraphicsResources(window);
  }
}

namespace
{
// The volume property's first colour and opacity functions as one piecewise-linear function of
// colour and extinction: breakpoints at every node of both, and NonLinearSamples more in every
// segment that is not linear (midpoint, sharpness, colour space).
void BuildTransferFunction(vtkVolumeProperty* property, zoo::LinearTransferFunction& tf)
{
  const bool gray = property->GetColorChannels(0) == 1;
  vtkColorTransferFunction* color = gray ? nullptr : property->GetRGBTransferFunction(0);
  vtkPiecewiseFunction* grayFunction = gray ? property->GetGrayTransferFunction(0) : nullptr;
  vtkPiecewiseFunction* opacity = property->GetScalarOpacity(0);
  const double unit = std::max(property->GetScalarOpacityUnitDistance(0), 1e-300);

  std::set<double> values;
  auto addPiecewise = [&values](vtkPiecewiseFunction* f) {
    double node[4];
    const int n = f->GetSize();
    for (int i = 0; i < n; ++i)
    {
      f->GetNodeValue(i, node);
      values.insert(node[0]);
      const bool linear = node[2] == 0.5 && node[3] == 0.0;
      if (!linear && i + 1 < n)
      {
        double next[4];
        f->GetNodeValue(i + 1, next);
        for (int k = 1; k < NonLinearSamples; ++k)
        {
          values.insert(node[0] + (next[0] - node[0]) * k / NonLinearSamples);
        }
      }
    }
  };
  addPiecewise(opacity);
  if (gray)
  {
    addPiecewise(grayFunction);
  }
  else
  {
    double node[6];
    const int n = color->GetSize();
    const bool rgbSpace = color->GetColorSpace() == VTK_CTF_RGB;
    for (int i = 0; i < n; ++i)
    {
      color->GetNodeValue(i, node);
      values.insert(node[0]);
      const bool linear = rgbSpace && node[4] == 0.5 && node[5] == 0.0;
      if (!linear && i + 1 < n)
      {
        double next[6];
        color->GetNodeValue(i + 1, next);
        for (int k = 1; k < NonLinearSamples; ++k)
        {
          values.insert(node[0] + (next[0] - node[0]) * k / NonLinearSamples);
        }
      }
    }
  }
  tf.Values.assign(values.begin(), values.end());
  const std::size_t n = tf.Values.size();
  tf.Red.resize(n);
  tf.Green.resize(n);
  tf.Blue.resize(n);
  tf.Extinction.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const double s = tf.Values[i];
    double rgb[3];
    if (gray)
    {
      rgb[0] = rgb[1] = rgb[2] = grayFunction->GetValue(s);
    }
    else
    {
      color->GetColor(s, rgb);
    }
    tf.Red[i] = rgb[0];
    tf.Green[i] = rgb[1];
    tf.Blue[i] = rgb[2];
    tf.Extinction[i] = std::max(0.0, opacity->GetValue(s)) / unit;
  }
  if (n == 0)
  {
    // No nodes at all: nothing is opaque.
    tf.Values = { 0.0 };
    tf.Red = tf.Green = tf.Blue = tf.Extinction = { 0.0 };
  }
}
}

void vtkZooProjectedCellMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  vtkInternals& in = *this->Internals;
  this->NumberOfCellsDrawn = this->NumberOfCellsTraced = this->NumberOfTransparentCells = 0;
  this->NumberOfConvexCells = 0;
  this->NumberOfCulledCells = this->NumberOfSegments = this->NumberOfThinSegments = 0;
  this->DecompositionSeconds = this->SortSeconds = this->ProjectionSeconds = 0.0;
  this->TimeToDraw = 0.0;
  if (!ren || !vol)
  {
    return;
  }
  if (this->GetNumberOfInputConnections(0) == 0)
  {
    vtkErrorMacro(<< "No input: nothing drawn");
    return;
  }
  this->GetInputAlgorithm()->Update();
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::SafeDownCast(this->GetInput());
  if (!input)
  {
    vtkErrorMacro(<< "The input is a "
                  << (this->GetInput() ? this->GetInput()->GetClassName() : "null data set")
                  << ", not a vtkUnstructuredGrid: nothing drawn");
    return;
  }
  if (input->GetNumberOfCells() == 0)
  {
    vtkWarningMacro(<< GetNoCellsWarning());
    return;
  }
  this->InvokeEvent(vtkCommand::VolumeMapperRenderStartEvent, nullptr);

  // 1. The cells: a presorted input as it is, anything else through the decomposition.
  vtkIdTypeArray* presorted =
    vtkIdTypeArray::SafeDownCast(input->GetFieldData()->GetArray("VisibilityOrder"));
  in.Presorted = presorted && presorted->GetNumberOfComponents() == 1 &&
    presorted->GetNumberOfTuples() == input->GetNumberOfCells();
  if (in.Presorted)
  {
    in.Cells = input;
  }
  else
  {
    const auto start = std::chrono::steady_clock::now();
    if (in.Decomposition->GetInput() != input)
    {
      in.Decomposition->SetInputData(input);
    }
    const vtkMTimeType before = in.Decomposition->GetOutput()->GetMTime();
    in.Decomposition->Update();
    if (in.Decomposition->GetOutput()->GetMTime() != before)
    {
      this->DecompositionSeconds = SecondsSince(start);
    }
    in.Cells = in.Decomposition->GetOutput();
    if (*in.Decomposition->GetInputProblem())
    {
      vtkErrorMacro(<< "The input mesh is malformed: " << in.Decomposition->GetInputProblem()
                    << ": nothing drawn");
      this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);
      return;
    }
    if (in.Decomposition->GetErrorCode() != 0 || in.Cells->GetNumberOfCells() == 0)
    {
      vtkErrorMacro(<< "The decomposition of the input left no cells to draw (see its messages)");
      this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);
      return;
    }
  }
  vtkUnstructuredGrid* cells = in.Cells;

  // 2. What is derived from the cells, each redone only when its source changed.
  if (in.TopologyOf != cells || in.TopologyTime < cells->GetMTime())
  {
    zoo::FlattenCells(cells, in.Offsets, in.Connectivity, in.OffsetsAt, in.ConnectivityAt);
    in.TopologyOf = cells;
    in.TopologyTime = cells->GetMTime();
    // A presorted input skips the decomposition, which checks all this for everything else.
    in.TopologyProblem = in.Presorted ? zoo::CheckMesh(cells).Describe() : std::string();
  }
  if (!in.TopologyProblem.empty())
  {
    vtkErrorMacro(<< "The presorted input is malformed (" << in.TopologyProblem
                  << "): nothing drawn");
    this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);
    return;
  }
  vtkPoints* points = cells->GetPoints();
  vtkMatrix4x4* matrix = vol->GetMatrix();
  const vtkMTimeType pointsTime = std::max({ points->GetMTime(), matrix->GetMTime(), in.TopologyTime });
  if (in.PointsTime != pointsTime)
  {
    const vtkIdType np = points->GetNumberOfPoints();
    in.WorldPoints.resize(3 * np);
    for (vtkIdType i = 0; i < np; ++i)
    {
      double p[4] = { 0, 0, 0, 1 };
      points->GetPoint(i, p);
      double w[4];
      matrix->MultiplyPoint(p, w);
      for (int k = 0; k < 3; ++k)
      {
        in.WorldPoints[3 * i + k] = w[k] / w[3];
      }
    }
    // The convex cells, drawn by their hulls in software (which of them are convex depends on
    // the points only: done once per change of them, not per frame).
    zoo::RasterMesh shape;
    shape.Points = in.WorldPoints.data();
    shape.NumberOfPoints = np;
    shape.Offsets = in.OffsetsAt;
    shape.Connectivity = in.ConnectivityAt;
    shape.Types = cells->GetCellTypesArray()->GetPointer(0);
    shape.NumberOfCells = cells->GetNumberOfCells();
    zoo::MarkConvexCells(shape, in.Convex);
    in.PointsTime = pointsTime;
  }
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(
    cells, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!scalars)
  {
    vtkErrorMacro(<< "No scalars to render (scalar mode " << this->GetScalarModeAsString()
                  << (this->ArrayAccessMode == VTK_GET_ARRAY_BY_NAME
                         ? ", array \"" + std::string(this->ArrayName ? this->ArrayName : "") + "\""
                         : std::string())
                  << "): nothing drawn");
    this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);
    return;
  }
  if (in.ScalarsOf != scalars || in.ScalarsTime < std::max(scalars->GetMTime(), in.TopologyTime))
  {
    const vtkIdType n = scalars->GetNumberOfTuples();
    in.Scalars.resize(n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      in.Scalars[i] = scalars->GetComponent(i, 0);
    }
    in.ScalarsOf = scalars;
    in.ScalarsTime = std::max(scalars->GetMTime(), in.TopologyTime);
    in.CellScalars = cellFlag == 1;
  }
  vtkVolumeProperty* property = vol->GetProperty();
  if (in.PropertyOf != property || in.PropertyTime < property->GetMTime())
  {
    BuildTransferFunction(property, in.TransferFunction);
    ++in.TransferFunctionVersion;
    in.PropertyOf = property;
    in.PropertyTime = property->GetMTime();
  }

  // The scalars must cover the cells (or points) drawn; checked before any sorting.
  const vtkIdType scalarsNeeded = in.CellScalars ? cells->GetNumberOfCells() : points->GetNumberOfPoints();
  if (static_cast<vtkIdType>(in.Scalars.size()) != scalarsNeeded)
  {
    vtkErrorMacro(<< "The scalar array has " << in.Scalars.size() << " tuples for "
                  << scalarsNeeded << (in.CellScalars ? " cells" : " points")
                  << ": nothing drawn");
    this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);
    return;
  }

  // 3. The view.
  int width = 0, height = 0, x0 = 0, y0 = 0;
  ren->GetTiledSizeAndOrigin(&width, &height, &x0, &y0);
  if (width <= 0 || height <= 0)
  {
    this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);
    return;
  }
  vtkCamera* camera = ren->GetActiveCamera();
  zoo::RasterView view;
  vtkMatrix4x4* composite = camera->GetCompositeProjectionTransformMatrix(
    static_cast<double>(width) / height, -1.0, 1.0);
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      view.Composite[4 * r + c] = composite->GetElement(r, c);
    }
  }
  view.Width = width;
  view.Height = height;
  view.Parallel = camera->GetParallelProjection() != 0;
  camera->GetPosition(view.Eye);
  camera->GetDirectionOfProjection(view.ViewDirection);
  this->LastDepthBufferRead = false;
  if (this->UseDepthBuffer && ren->GetRenderWindow() && DepthMayHoldGeometry(ren, vol))
  {
    in.Depth.resize(static_cast<std::size_t>(width) * height);
    if (ren->GetRenderWindow()->GetZbufferData(
          x0, y0, x0 + width - 1, y0 + height - 1, in.Depth.data()) != 0)
    {
      view.OpaqueDepth = in.Depth.data();
      this->LastDepthBufferRead = true;
    }
  }

  // The projection: PROJECTION_AUTO asks the context's renderer once per window.
  vtkRenderWindow* renderWindow = ren->GetRenderWindow();
  auto* openGLWindow = vtkOpenGLRenderWindow::SafeDownCast(renderWindow);
  if (renderWindow != in.RendererOf)
  {
    in.RendererOf = renderWindow;
    in.Renderer.clear();
    if (openGLWindow)
    {
      openGLWindow->MakeCurrent();
      if (const GLubyte* name = glGetString(GL_RENDERER))
      {
        in.Renderer = reinterpret_cast<const char*>(name);
      }
    }
    in.RendererIsCPU = IsCPURasterizer(in.Renderer.c_str());
  }
  const bool wantHardware = this->ProjectionMode == PROJECTION_HARDWARE ||
    (this->ProjectionMode == PROJECTION_AUTO && openGLWindow &&
      !in.RendererIsCPU);

  // 4. The order: sorted again only when the cells, the view (the projection's x, y and w rows:
  // the depth range does not change the order), the volume's matrix, the viewport or the sort
  // mode changed (a new transfer function alone keeps it).
  const auto sortStart = std::chrono::steady_clock::now();
  vtkInternals::OrderKey key;
  key.Cells = cells;
  key.CellsTime = cells->GetMTime();
  for (int k = 0; k < 16; ++k)
  {
    key.View[k] = (k / 4 == 2) ? 0.0 : view.Composite[k];
    key.Model[k] = matrix->GetElement(k / 4, k % 4);
  }
  key.Width = width;
  key.Height = height;
  // The software projection draws front to back: the exact sort makes that order itself (and
  // hands it out as it goes), so the order's direction is part of what it was made for.
  const bool frontToBack = !wantHardware && this->SortMode != SORT_CELL_CENTER;
  key.SortMode = 2 * this->SortMode + (frontToBack ? 1 : 0);
  const bool reuseOrder = !in.Presorted && in.LastOrderKey == key &&
    in.OrderCount == cells->GetNumberOfCells() &&
    (in.ExactOrderTime == 0 || in.ExactOrderTime == in.Sort->GetOrder()->GetMTime());
  if (!reuseOrder)
  {
    in.OwnOrder = std::vector<vtkIdType>();
    in.OrderAt = nullptr;
    in.OrderCount = 0;
    in.ExactOrderTime = 0;
    in.OrderFrontToBack = false;
  }
  in.LastOrderKey = key;
  in.WaitedSeconds = 0.0; // this frame's waits for a background sort only
  if (reuseOrder)
  {
    // The order of the last render still holds.
  }
  else if (in.Presorted)
  {
    const vtkIdType nc = cells->GetNumberOfCells();
    in.OwnOrder.reserve(nc);
    for (vtkIdType i = 0; i < nc; ++i)
    {
      const vtkIdType id = presorted->GetValue(i);
      if (id < 0 || id >= nc)
      {
        vtkErrorMacro(<< "VisibilityOrder holds cell id " << id << " at " << i
                      << ", outside [0, " << nc << "): nothing drawn");
        this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);
        return;
      }
      in.OwnOrder.push_back(id);
    }
    in.OrderAt = in.OwnOrder.data();
    in.OrderCount = nc;
  }
  else
  {
    vtkVisibilitySort* sort = in.Sort;
    if (this->SortMode == SORT_CELL_CENTER)
    {
      sort = in.CenterSort;
    }
    else
    {
      in.Sort->SetSortMode(this->SortMode == SORT_MPVO
          ? vtkZooVisibilitySort::Mpvo
          : (this->SortMode == SORT_SXMPVO ? vtkZooVisibilitySort::Sxmpvo : vtkZooVisibilitySort::Auto));
      in.Sort->SetViewportSize(width, height);
    }
    if (sort->GetInput() != cells)
    {
      sort->SetInput(cells);
    }
    sort->SetCamera(camera);
    sort->SetModelTransform(matrix);
    sort->SetDirection(
      frontToBack ? vtkVisibilitySort::FRONT_TO_BACK : vtkVisibilitySort::BACK_TO_FRONT);
    // In the background the blocks are smaller: the projection starts on the first one.
    const bool overlap = this->OverlapSortAndProjection && sort == in.Sort.GetPointer();
    in.Sort->SetSortInBackground(overlap);
    sort->SetMaxCellsReturned(overlap ? vtkZooVisibilitySort::BACKGROUND_BLOCK_CELLS : 1 << 16);
    sort->InitTraversal();
    in.PendingSort = overlap ? in.Sort.GetPointer() : nullptr;
    if (sort == in.Sort.GetPointer())
    {
      // The exact sort's own order, read where it lies; its blocks only count it in.
      in.OrderFrontToBack = frontToBack;
      in.OrderAt = in.Sort->GetOrder()->GetPointer(0);
      in.ExactOrderTime = in.Sort->GetOrder()->GetMTime();
      if (!overlap)
      {
        while (vtkIdTypeArray* block = sort->GetNextCells())
        {
          in.OrderCount += block->GetNumberOfTuples();
        }
      }
    }
    else
    {
      in.OwnOrder.reserve(cells->GetNumberOfCells());
      while (vtkIdTypeArray* block = sort->GetNextCells())
      {
        const vtkIdType* ids = block->GetPointer(0);
        in.OwnOrder.insert(in.OwnOrder.end(), ids, ids + block->GetNumberOfTuples());
      }
      in.OrderAt = in.OwnOrder.data();
      in.OrderCount = static_cast<vtkIdType>(in.OwnOrder.size());
    }
  }
  this->SortSeconds = reuseOrder ? 0.0 : SecondsSince(sortStart);

  // 5. The projection.
  const auto projectionStart = std::chrono::steady_clock::now();
  zoo::RasterMesh mesh;
  mesh.Points = in.WorldPoints.data();
  mesh.NumberOfPoints = points->GetNumberOfPoints();
  mesh.Offsets = in.OffsetsAt;
  mesh.Connectivity = in.ConnectivityAt;
  mesh.Types = cells->GetCellTypesArray()->GetPointer(0);
  mesh.NumberOfCells = cells->GetNumberOfCells();
  mesh.Scalars = in.Scalars.data();
  mesh.CellScalars = in.CellScalars;
  mesh.Convex = in.Convex.data();
  in.Image.resize(static_cast<std::size_t>(width) * height * 4);
  // The pixels the projection changed (the software projection reports its region; the hardware
  // one reads back the whole image).
  int region[4] = { 0, width - 1, 0, height - 1 };
  bool hardware = wantHardware;
  std::string problem;
  // Hardware projection: planes and scalar functions about the mesh's centre, and the matrix that
  // takes a fragment back to those coordinates.
  zoo::FanSettings fanSettings;
  zoo::FanCompositor::Frame frame;
  if (hardware)
  {
    double bounds[6];
    cells->GetPoints()->GetBounds(bounds);
    double centre[4] = { 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
      0.5 * (bounds[4] + bounds[5]), 1.0 };
    double world[4];
    matrix->MultiplyPoint(centre, world);
    vtkNew<vtkMatrix4x4> inverse;
    vtkMatrix4x4::Invert(composite, inverse);
    for (int r = 0; r < 4; ++r)
    {
      for (int c = 0; c < 4; ++c)
      {
        // Translate by -origin after the inverse projection: rows 0-2 minus origin times row 3.
        const double shift = r < 3 ? world[r] / world[3] * inverse->GetElement(3, c) : 0.0;
        frame.NdcToWorld[4 * r + c] = inverse->GetElement(r, c) - shift;
      }
    }
    for (int k = 0; k < 3; ++k)
    {
      fanSettings.Origin[k] = world[k] / world[3];
    }
    frame.OpaqueDepth = view.OpaqueDepth;
    frame.TransferFunction = &in.TransferFunction;
    frame.TransferFunctionVersion = in.TransferFunctionVersion;
    frame.FragmentColors = this->FragmentColors;
  }
  if (hardware &&
    (!openGLWindow || !in.Compositor.Begin(openGLWindow, width, height, frame, problem)))
  {
    if (!in.WarnedNoHardware && this->ProjectionMode == PROJECTION_HARDWARE)
    {
      vtkWarningMacro(<< "Hardware projection is not available ("
                      << (openGLWindow ? problem : std::string("not an OpenGL window"))
                      << "): projecting in software");
      in.WarnedNoHardware = true;
    }
    hardware = false;
  }
  this->LastProjectionMode = hardware ? PROJECTION_HARDWARE : PROJECTION_SOFTWARE;
  if (hardware)
  {
    in.Image.assign(in.Image.size(), 0.0); // read back whole; black should it not be
    fanSettings.VertexColors = !in.Compositor.GetFragmentColors();
    const zoo::FanStatistics total =
      in.ProjectHardware(this, ren, mesh, view, this->NumberOfThreads, fanSettings);
    this->NumberOfCellsDrawn = total.CellsDrawn;
    this->NumberOfCellsTraced = total.CellsClipped;
    this->NumberOfTransparentCells = total.CellsTransparent;
    this->NumberOfCulledCells = total.CellsCulled;
    this->NumberOfSegments = total.Integrations;
    if (total.CellsUndrawable > 0)
    {
      vtkErrorMacro(<< total.CellsUndrawable << " cells of types without faces reached the projection");
    }
  }
  else
  {
    zoo::RasterSettings settings;
    settings.Threads = this->NumberOfThreads;
    settings.Tolerance = this->IntegrationTolerance;
    settings.OverBlack = true; // the volume alone; what lies behind it is the window's
    settings.Abort = [renderWindow] { return renderWindow && renderWindow->CheckAbortStatus(); };
    settings.Progress = [this](double fraction) {
      this->InvokeEvent(vtkCommand::VolumeMapperRenderProgressEvent, &fraction);
    };
    // Front to back (the exact sort's own order), taken chunk by chunk while a background sort
    // is still making it; back to front (the centre sort, a presorted input, or a hardware
    // projection that fell back) whole.
    vtkIdType cells = in.OrderCount;
    if (in.OrderFrontToBack)
    {
      cells = mesh.NumberOfCells;
      settings.OrderFrontToBack = true;
      settings.Available = [&in](vtkIdType needed) {
        in.EnsureOrder(needed);
        return in.OrderCount;
      };
    }
    else
    {
      in.FinishOrder();
      cells = in.OrderCount;
    }
    const zoo::RasterStatistics stats = zoo::RasterizeCells(mesh, in.OrderAt, cells,
      in.TransferFunction, view, settings, in.Image, in.Workspace);
    this->NumberOfCellsDrawn = stats.CellsDrawn;
    this->NumberOfCellsTraced = stats.CellsTraced;
    this->NumberOfConvexCells = stats.CellsConvex;
    this->NumberOfTransparentCells = stats.CellsTransparent;
    this->NumberOfCulledCells = stats.CellsCulled;
    this->NumberOfSegments = stats.SegmentsIntegrated;
    this->NumberOfThinSegments = stats.SegmentsThin;
    std::copy(stats.Region, stats.Region + 4, region);
    if (stats.CellsUndrawable > 0)
    {
      vtkErrorMacro(<< stats.CellsUndrawable << " cells of types without faces reached the projection");
    }
  }

  // 6. The float image, and the same drawn over the scene: only the region the projection
  // changed is converted and drawn; the float image is transparent black elsewhere.
  int dimensions[3];
  in.FloatImage->GetDimensions(dimensions);
  const vtkIdType pixels = static_cast<vtkIdType>(width) * height;
  vtkSmartPointer<vtkFloatArray> rgba =
    vtkFloatArray::SafeDownCast(in.FloatImage->GetPointData()->GetScalars());
  // The texture is the whole viewport, as VTK's helper resamples it (by (n - 1)/n texels) for
  // the size it is given: a smaller one would move its pixels.
  const bool sameSize = rgba && dimensions[0] == width && dimensions[1] == height &&
    rgba->GetNumberOfTuples() == pixels && rgba->GetNumberOfComponents() == 4 &&
    in.DisplayImage.size() == 4 * static_cast<std::size_t>(pixels);
  if (!sameSize)
  {
    in.FloatImage->SetDimensions(width, height, 1);
    rgba = vtkSmartPointer<vtkFloatArray>::New();
    rgba->SetName("RGBA");
    rgba->SetNumberOfComponents(4);
    rgba->SetNumberOfTuples(pixels);
    std::fill(rgba->GetPointer(0), rgba->GetPointer(0) + 4 * pixels, 0.0f);
    in.DisplayImage.assign(4 * static_cast<std::size_t>(pixels), 0);
  }
  else
  {
    // Both are zero outside what the last render wrote: only that is cleared.
    const int* last = in.WrittenRegion;
    for (int j = last[2]; j <= last[3] && last[0] <= last[1]; ++j)
    {
      const std::size_t at = 4 * (static_cast<std::size_t>(j) * width + last[0]);
      const std::size_t n = 4 * static_cast<std::size_t>(last[1] - last[0] + 1);
      std::fill_n(rgba->GetPointer(0) + at, n, 0.0f);
      std::fill_n(in.DisplayImage.data() + at, n, static_cast<unsigned short>(0));
    }
  }
  float* out = rgba->GetPointer(0);
  const int regionWidth = std::max(0, region[1] - region[0] + 1);
  const int regionHeight = std::max(0, region[3] - region[2] + 1);
  std::copy(region, region + 4, in.WrittenRegion);
  // Split over the projection's threads; rounding to nearest by adding a half (the value is in
  // [0, 65535]), not by a library call.
  const int converters = std::max(1, std::min({ this->NumberOfThreads, 16, regionHeight }));
  zoo::ParallelFor(converters, [&](int t) {
    for (int r = t; r < regionHeight; r += converters)
    {
      const std::size_t at = 4 * (static_cast<std::size_t>(region[2] + r) * width + region[0]);
      const double* image = in.Image.data() + at;
      float* floats = out + at;
      unsigned short* display = in.DisplayImage.data() + at;
      for (int i = 0; i < 4 * regionWidth; ++i)
      {
        floats[i] = static_cast<float>(image[i]);
        const double clamped = std::min(1.0, std::max(0.0, image[i]));
        display[i] = static_cast<unsigned short>(clamped * 65535.0 + 0.5);
      }
    }
  });
  rgba->Modified();
  in.FloatImage->GetPointData()->SetScalars(rgba);
  in.HaveImage = true;
  in.FinishOrder(); // after an abort too: the order is kept for the next render
  // The time the projection waited for the background sort is the sort's share of the frame.
  this->SortSeconds += in.WaitedSeconds;
  this->ProjectionSeconds = SecondsSince(projectionStart) - in.WaitedSeconds;
  // vtkAbstractMapper's own measure, read by LOD props and ParaView.
  this->TimeToDraw = this->DecompositionSeconds + this->SortSeconds + this->ProjectionSeconds;

  if (!in.Display)
  {
    in.Display = vtkSmartPointer<vtkOpenGLRayCastImageDisplayHelper>::New();
    in.Display->SetPreMultipliedColors(1);
  }
  if (regionWidth > 0 && regionHeight > 0)
  {
    int size[2] = { width, height };
    int origin[2] = { 0, 0 };
    in.Display->RenderTexture(vol, ren, size, size, size, origin, -1.0f, in.DisplayImage.data());
  }
  this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);
}

void vtkZooProjectedCellMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  static const char* projectionNames[] = { "Hardware", "Software", "Auto" };
  os << indent << "ProjectionMode: " << projectionNames[this->ProjectionMode] << "\n";
  os << indent << "LastProjectionMode: " << projectionNames[this->LastProjectionMode] << "\n";
  os << indent << "LastRendererString: " << this->Internals->Renderer << "\n";
  static const char* sortNames[] = { "Auto", "Mpvo", "Sxmpvo", "CellCenter" };
  os << indent << "SortMode: " << sortNames[this->SortMode] << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "UseDepthBuffer: " << (this->UseDepthBuffer ? "On" : "Off") << "\n";
  os << indent << "LastDepthBufferRead: " << (this->LastDepthBufferRead ? "yes" : "no") << "\n";
  os << indent << "FragmentColors: " << (this->FragmentColors ? "On" : "Off") << "\n";
  os << indent << "IntegrationTolerance: " << this->IntegrationTolerance << "\n";
  os << indent << "OverlapSortAndProjection: " << (this->OverlapSortAndProjection ? "On" : "Off")
     << "\n";
  os << indent << "NumberOfCellsDrawn: " << this->NumberOfCellsDrawn << "\n";
  os << indent << "NumberOfCellsTraced: " << this->NumberOfCellsTraced << "\n";
  os << indent << "NumberOfConvexCells: " << this->NumberOfConvexCells << "\n";
  os << indent << "NumberOfTransparentCells: " << this->NumberOfTransparentCells << "\n";
  os << indent << "NumberOfCulledCells: " << this->NumberOfCulledCells << "\n";
  os << indent << "NumberOfSegments: " << this->NumberOfSegments << "\n";
  os << indent << "NumberOfThinSegments: " << this->NumberOfThinSegments << "\n";
  os << indent << "DecompositionSeconds: " << this->DecompositionSeconds << "\n";
  os << indent << "SortSeconds: " << this->SortSeconds << "\n";
  os << indent << "ProjectionSeconds: " << this->ProjectionSeconds << "\n";
}
