// vtkZooProjectedCellMapper in a VTK scene: the mixed mesh su2_knowles_beam_mixed.vtu
// (hexahedra, wedges, pyramids, drawn as they are) with an opaque sphere cutting into it, through
// the headless window, in hardware projection. Checks: the hardware projection is
// used and agrees with the software projection to a stated bound; the image matches the baseline
// and is not blank; the sphere hides
// the volume behind it (the float image loses opacity where the sphere is in front); a second
// render of an unchanged scene reuses the decomposition; a changed transfer function changes the
// image; progress events arrive; threads do not change the image; and bad input is refused with a
// clear message (not an unstructured grid, no scalars, no cells).
#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPolyDataMapper.h"
#include "vtkRegressionTestImage.h"
#include "vtkRenderer.h"
#include "vtkSphereSource.h"
#include "vtkTestUtilities.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtkZooCellDecomposition.h"
#include "vtkZooOSMesaRenderWindow.h"
#include "vtkZooProjectedCellMapper.h"
#include "vtkZooTransferFunction.h"
#include "vtkZooVisibilitySortFilter.h"

#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"

#include "zooTestSupport.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

namespace
{
// Counts VolumeMapperRenderProgressEvent and keeps the last fraction.
class ProgressCounter : public vtkCommand
{
public:
  static ProgressCounter* New() { return new ProgressCounter; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    ++this->Count;
    this->Last = data ? *static_cast<double*>(data) : -1.0;
  }
  int Count = 0;
  double Last = -1.0;
};

std::vector<float> Pixels(vtkImageData* image)
{
  std::vector<float> out;
  if (!image)
  {
    return out;
  }
  vtkFloatArray* a = vtkFloatArray::SafeDownCast(image->GetPointData()->GetScalars());
  if (a)
  {
    out.assign(a->GetPointer(0), a->GetPointer(0) + a->GetNumberOfValues());
  }
  return out;
}

double TotalAlpha(const std::vector<float>& rgba)
{
  double sum = 0.0;
  for (std::size_t i = 3; i < rgba.size(); i += 4)
  {
    sum += rgba[i];
  }
  return sum;
}
}

int TestZooProjectedCellMapper(int argc, char* argv[])
{
  char* meshPath = vtkTestUtilities::ExpandDataFileName(argc, argv, "su2_knowles_beam_mixed.vtu");
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(meshPath);
  delete[] meshPath;
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  ZOO_CHECK(grid->GetNumberOfCells() == 11744);
  double range[2];
  grid->GetPointData()->GetScalars()->GetRange(range);

  vtkNew<vtkZooTransferFunction> transfer;
  transfer->SetDefault();
  transfer->SetUnitDistance(vtkZooTransferFunction::DefaultUnitDistance(grid->GetBounds()));
  vtkNew<vtkVolumeProperty> property;
  transfer->Apply(property, range, false);

  vtkNew<vtkZooProjectedCellMapper> mapper;
  mapper->SetInputConnection(reader->GetOutputPort());
  vtkNew<ProgressCounter> progress;
  mapper->AddObserver(vtkCommand::VolumeMapperRenderProgressEvent, progress);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);

  // An opaque sphere at the mesh's centre, big enough to stick out of it.
  double bounds[6];
  grid->GetBounds(bounds);
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
    0.5 * (bounds[4] + bounds[5]));
  sphere->SetRadius(0.3 * (bounds[3] - bounds[2]));
  sphere->SetThetaResolution(32);
  sphere->SetPhiResolution(32);
  vtkNew<vtkPolyDataMapper> sphereMapper;
  sphereMapper->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> sphereActor;
  sphereActor->SetMapper(sphereMapper);

  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  renderer->SetBackground(0, 0, 0);
  renderer->SetBackgroundAlpha(0);
  vtkNew<vtkZooOSMesaRenderWindow> window;
  window->SetAlphaBitPlanes(1);
  window->SetMultiSamples(0);
  window->SetSize(300, 300);
  window->AddRenderer(renderer);
  renderer->ResetCamera();
  renderer->GetActiveCamera()->Azimuth(30);
  renderer->GetActiveCamera()->Elevation(20);
  renderer->ResetCameraClippingRange();

  // The default projection, auto: software where OpenGL runs on the CPU (OSMesa: llvmpipe here),
  // hardware on a GPU; decided by the context's renderer string.
  ZOO_CHECK(mapper->GetProjectionMode() == vtkZooProjectedCellMapper::PROJECTION_AUTO,
    "the projection is automatic by default");
  window->Render();
  const std::string glRenderer = mapper->GetLastRendererString();
  ZOO_CHECK(!glRenderer.empty(), "the mapper read the context's renderer string");
  ZOO_CHECK(mapper->GetLastProjectionMode() ==
      (vtkZooProjectedCellMapper::IsCPURasterizer(glRenderer.c_str())
          ? vtkZooProjectedCellMapper::PROJECTION_SOFTWARE
          : vtkZooProjectedCellMapper::PROJECTION_HARDWARE),
    "auto projects in software on a CPU rasterizer, in hardware otherwise (renderer '" +
      glRenderer + "')");
  for (const char* cpu : { "llvmpipe (LLVM 15.0.6, 256 bits)", "LLVMPIPE", "softpipe",
         "Software Rasterizer", "SwiftShader Device (Subzero)", "GDI Generic",
         "D3D12 (Microsoft Basic Render Driver)" })
  {
    ZOO_CHECK(vtkZooProjectedCellMapper::IsCPURasterizer(cpu),
      std::string("a CPU rasterizer: ") + cpu);
  }
  for (const char* gpu : { "NVIDIA GeForce RTX 3080/PCIe/SSE2",
         "Mesa Intel(R) UHD Graphics 620 (KBL GT2)", "AMD Radeon RX 6800 (radeonsi, navi21)",
         "Apple M1", "" })
  {
    ZOO_CHECK(!vtkZooProjectedCellMapper::IsCPURasterizer(gpu),
      std::string("not a CPU rasterizer: '") + gpu + "'");
  }
  ZOO_CHECK(!vtkZooProjectedCellMapper::IsCPURasterizer(nullptr), "null: not a CPU rasterizer");

  // The volume alone first, in software and then hardware projection.
  mapper->SetProjectionModeToSoftware();
  window->Render();
  const std::vector<float> software = Pixels(mapper->GetFloatImage());
  ZOO_CHECK(!mapper->GetLastDepthBufferRead(),
    "the volume alone: the window's depth is not read (it can only hold the far plane)");
  renderer->PreserveDepthBufferOn();
  window->Render();
  ZOO_CHECK(mapper->GetLastDepthBufferRead() && Pixels(mapper->GetFloatImage()) == software,
    "a renderer keeping earlier depth: the depth is read (here all far: the same image)");
  renderer->PreserveDepthBufferOff();
  {
    // A smaller view after a larger one: only the pixels the last render wrote are cleared, and
    // the image (float and in the window) is the one a fresh mapper draws.
    vtkCamera* camera = renderer->GetActiveCamera();
    camera->Zoom(0.4);
    window->Render();
    const std::vector<float> smaller = Pixels(mapper->GetFloatImage());
    vtkNew<vtkUnsignedCharArray> shown;
    window->GetRGBACharPixelData(0, 0, 299, 299, 0, shown);
    vtkNew<vtkZooProjectedCellMapper> fresh;
    fresh->SetInputConnection(reader->GetOutputPort());
    fresh->SetProjectionModeToSoftware();
    volume->SetMapper(fresh);
    window->Render();
    vtkNew<vtkUnsignedCharArray> freshShown;
    window->GetRGBACharPixelData(0, 0, 299, 299, 0, freshShown);
    ZOO_CHECK(Pixels(fresh->GetFloatImage()) == smaller && TotalAlpha(smaller) > 0.0 &&
        TotalAlpha(smaller) < TotalAlpha(software),
      "a smaller view after a larger one: the same float image as a fresh mapper's");
    bool sameShown = shown->GetNumberOfValues() == freshShown->GetNumberOfValues();
    for (vtkIdType i = 0; sameShown && i < shown->GetNumberOfValues(); ++i)
    {
      sameShown = shown->GetValue(i) == freshShown->GetValue(i);
    }
    ZOO_CHECK(sameShown, "a smaller view after a larger one: the same window as a fresh mapper's");
    volume->SetMapper(mapper);
    camera->Zoom(1.0 / 0.4);
    window->Render();
    ZOO_CHECK(Pixels(mapper->GetFloatImage()) == software, "back to the first view: its image");
  }
  mapper->SetProjectionModeToHardware();
  window->Render();
  ZOO_CHECK(mapper->GetLastProjectionMode() == vtkZooProjectedCellMapper::PROJECTION_HARDWARE,
    "the hardware projection is available through OSMesa");
  const std::vector<float> alone = Pixels(mapper->GetFloatImage());
  auto compare = [](const std::vector<float>& a, const std::vector<float>& b, double& largest) {
    double sum = 0.0;
    largest = a.size() == b.size() ? 0.0 : 1.0;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
    {
      const double d = std::fabs(static_cast<double>(a[i]) - b[i]);
      sum += d * d;
      largest = std::max(largest, d);
    }
    return std::sqrt(sum / std::max<std::size_t>(1, a.size()));
  };
  {
    // Each fragment integrates its colour as the software projection integrates each pixel's
    // segments: the same image up to float rounding. Measured (2026-12-15): RMSE 7.3e-7, max
    // 9.0e-5; the bounds are a little above.
    ZOO_CHECK(mapper->GetFragmentColors(), "fragment colours by default");
    double largest = 0.0;
    const double rmse = compare(alone, software, largest);
    std::cout << "hardware against software: RMSE " << rmse << ", max " << largest << "\n";
    ZOO_CHECK(software.size() == alone.size() && rmse < 5e-6 && largest < 5e-4,
      "hardware and software projections agree");
    // Colours integrated at the fan vertices and interpolated: farther from the software image.
    // Measured (2026-12-15): RMSE 0.0016, max 0.032.
    mapper->FragmentColorsOff();
    window->Render();
    const double vertexRmse = compare(Pixels(mapper->GetFloatImage()), software, largest);
    std::cout << "vertex colours against software: RMSE " << vertexRmse << ", max " << largest
              << "\n";
    ZOO_CHECK(vertexRmse > 10 * rmse && vertexRmse < 0.002 && largest < 0.05,
      "vertex colours: close to the software projection, not as close");
    mapper->FragmentColorsOn();
    window->Render();
    ZOO_CHECK(Pixels(mapper->GetFloatImage()) == alone, "fragment colours again: the same image");
  }
  ZOO_CHECK(alone.size() == 300u * 300u * 4u, "a float image of the viewport's size");
  const double aloneAlpha = TotalAlpha(alone);
  std::cout << "volume alone: total alpha " << aloneAlpha << ", cells drawn "
            << mapper->GetNumberOfCellsDrawn() << ", decomposition "
            << mapper->GetDecomposition()->GetNumberOfOutputCells() << " cells, "
            << progress->Count << " progress events\n";
  ZOO_CHECK(aloneAlpha > 0.05 * 300 * 300, "the volume covers a good part of the image");
  ZOO_CHECK(mapper->GetNumberOfCellsDrawn() > 10000, "the cells are drawn");
  ZOO_CHECK(mapper->GetDecomposition()->GetNumberOfOutputCells() < 2 * 11744,
    "the decomposition keeps most cells as they are");
  ZOO_CHECK(progress->Count > 0 && progress->Last >= 0.0 && progress->Last <= 1.0,
    "progress events with fractions");

  // Unchanged scene: the decomposition is reused, the image is the same.
  window->Render();
  ZOO_CHECK(mapper->GetDecompositionSeconds() == 0.0, "the decomposition is reused");
  ZOO_CHECK(Pixels(mapper->GetFloatImage()) == alone, "the same scene gives the same image");

  // Only the colour changes: the order is reused; the camera turns: it is sorted again.
  {
    vtkColorTransferFunction* colors = property->GetRGBTransferFunction();
    double rgb[3];
    colors->GetColor(range[0], rgb);
    colors->AddRGBPoint(range[0], 1.0 - rgb[0], rgb[1], rgb[2]);
    window->Render();
    const double reusedSort = mapper->GetSortSeconds();
    ZOO_CHECK(Pixels(mapper->GetFloatImage()) != alone, "a new colour function is used");
    colors->AddRGBPoint(range[0], rgb[0], rgb[1], rgb[2]);
    renderer->GetActiveCamera()->Azimuth(40);
    window->Render();
    std::cout << "sort seconds: " << reusedSort << " with the order reused, "
              << mapper->GetSortSeconds() << " after the camera turned\n";
    ZOO_CHECK(reusedSort == 0.0 && mapper->GetSortSeconds() > 0.0,
      "the order is reused until the camera moves");
    renderer->GetActiveCamera()->Azimuth(-40);
    window->Render();
    const std::vector<float> again = Pixels(mapper->GetFloatImage());
    double largest = again.size() == alone.size() ? 0.0 : 1.0;
    for (std::size_t i = 0; i < again.size() && i < alone.size(); ++i)
    {
      largest = std::max(largest, std::fabs(static_cast<double>(again[i]) - alone[i]));
    }
    // The camera turned back comes back up to rounding, so the image up to rounding too.
    ZOO_CHECK(largest < 1e-4, "the first view and colours again (max " + std::to_string(largest) + ")");
  }

  // One thread or three: the same image.
  mapper->SetNumberOfThreads(3);
  window->Render();
  ZOO_CHECK(Pixels(mapper->GetFloatImage()) == alone, "threads do not change the image");
  mapper->SetNumberOfThreads(1);

  // The sort on its own thread feeding the projection, or before it: the same image. (A new sort
  // mode forces a new sort; the beam is convex, so auto and MPVO give the same order.)
  ZOO_CHECK(mapper->GetOverlapSortAndProjection(), "the sort overlaps the projection by default");
  mapper->SetSortMode(vtkZooProjectedCellMapper::SORT_MPVO);
  window->Render();
  const double overlappedSort = mapper->GetSortSeconds();
  const std::vector<float> overlapped = Pixels(mapper->GetFloatImage());
  mapper->SetOverlapSortAndProjection(false);
  mapper->SetSortModeToAuto();
  window->Render();
  ZOO_CHECK(overlappedSort > 0.0 && mapper->GetSortSeconds() > 0.0, "both sorted anew");
  ZOO_CHECK(overlapped == alone && Pixels(mapper->GetFloatImage()) == alone,
    "the background sort does not change the image");
  mapper->SetOverlapSortAndProjection(true);

  // In software the exact sort makes a front-to-back order (the reversed graph) and the
  // projection takes it chunk by chunk while the sort runs on: the image of the sort run first,
  // bit for bit, and of the sorting filter's back-to-front order drawn backwards.
  mapper->SetProjectionModeToSoftware();
  mapper->SetSortMode(vtkZooProjectedCellMapper::SORT_MPVO);
  window->Render();
  const std::vector<float> softwareOverlapped = Pixels(mapper->GetFloatImage());
  ZOO_CHECK(mapper->GetLastProjectionMode() == vtkZooProjectedCellMapper::PROJECTION_SOFTWARE &&
      mapper->GetSortSeconds() > 0.0,
    "software, sorted anew in the background");
  mapper->SetOverlapSortAndProjection(false);
  mapper->SetSortModeToAuto();
  window->Render();
  const std::vector<float> softwareAfter = Pixels(mapper->GetFloatImage());
  ZOO_CHECK(softwareOverlapped == softwareAfter,
    "software: the background front-to-back sort does not change the image");
  mapper->SetOverlapSortAndProjection(true);
  {
    vtkNew<vtkZooVisibilitySortFilter> backToFront;
    backToFront->SetInputData(mapper->GetDecomposition()->GetOutput());
    backToFront->SetCamera(renderer->GetActiveCamera());
    backToFront->SetViewportSize(300, 300);
    vtkNew<vtkZooProjectedCellMapper> drawnBackwards;
    drawnBackwards->SetProjectionModeToSoftware();
    drawnBackwards->SetInputConnection(backToFront->GetOutputPort());
    volume->SetMapper(drawnBackwards);
    window->Render();
    ZOO_CHECK(Pixels(drawnBackwards->GetFloatImage()) == softwareAfter,
      "software: a back-to-front order drawn backwards gives the same image");
    volume->SetMapper(mapper);
  }
  mapper->SetProjectionModeToHardware();
  mapper->SetSortMode(vtkZooProjectedCellMapper::SORT_MPVO);
  window->Render();
  mapper->SetSortModeToAuto();

  // The visibility-sorting filter's output (the decomposed mesh with its order attached) drawn
  // as it is: the same order, so the same image.
  vtkNew<vtkZooVisibilitySortFilter> sortFilter;
  sortFilter->SetInputData(mapper->GetDecomposition()->GetOutput());
  sortFilter->SetCamera(renderer->GetActiveCamera());
  sortFilter->SetViewportSize(300, 300);
  vtkNew<vtkZooProjectedCellMapper> presorted;
  presorted->SetProjectionModeToHardware(); // as `alone` was drawn
  presorted->SetInputConnection(sortFilter->GetOutputPort());
  volume->SetMapper(presorted);
  window->Render();
  ZOO_CHECK(presorted->GetSortSeconds() < 0.5 && Pixels(presorted->GetFloatImage()) == alone,
    "the sorting filter's order gives the same image");
  ZOO_CHECK(presorted->GetDecomposition()->GetNumberOfInputCells() == 0,
    "a presorted input is not decomposed again");
  volume->SetMapper(mapper);

  // The opaque sphere hides the volume behind it.
  renderer->AddActor(sphereActor);
  renderer->ResetCameraClippingRange();
  window->Render();
  ZOO_CHECK(mapper->GetLastDepthBufferRead(), "an opaque actor beside it: the depth is read");
  const std::vector<float> withSphere = Pixels(mapper->GetFloatImage());
  const double sphereAlpha = TotalAlpha(withSphere);
  std::cout << "with the sphere: total alpha " << sphereAlpha << "\n";
  ZOO_CHECK(sphereAlpha < 0.95 * aloneAlpha, "the sphere hides part of the volume");
  ZOO_CHECK(sphereAlpha > 0.3 * aloneAlpha, "the volume in front of the sphere stays");
  const int retVal = vtkRegressionTestImage(window);
  ZOO_CHECK(retVal != vtkRegressionTester::FAILED, "the image matches the baseline");

  // A different transfer function: a different image.
  property->GetScalarOpacity()->RemoveAllPoints();
  property->GetScalarOpacity()->AddPoint(range[0], 0.0);
  property->GetScalarOpacity()->AddPoint(range[1], 1.0);
  window->Render();
  ZOO_CHECK(Pixels(mapper->GetFloatImage()) != withSphere, "a new opacity function is used");

  // Bad input: clear messages, nothing drawn, nothing crashes.
  {
    vtkNew<zootest::MessageCounter> messages;
    vtkNew<vtkZooProjectedCellMapper> bad;
    bad->AddObserver(vtkCommand::ErrorEvent, messages);
    bad->AddObserver(vtkCommand::WarningEvent, messages);
    vtkNew<vtkVolume> badVolume;
    badVolume->SetMapper(bad);
    badVolume->SetProperty(property);
    vtkNew<vtkRenderer> badRenderer;
    badRenderer->AddVolume(badVolume);
    window->AddRenderer(badRenderer);
    badRenderer->SetActiveCamera(renderer->GetActiveCamera());

    // VTK's superclass refuses the data set.
    vtkNew<vtkImageData> notAGrid;
    notAGrid->SetDimensions(2, 2, 2);
    bad->SetInputData(notAGrid);
    ZOO_CHECK(messages->ErrorText.find("requires vtkUnstructuredGridBase") != std::string::npos,
      "an image data input is refused: " + messages->ErrorText);

    messages->Reset();
    vtkNew<vtkUnstructuredGrid> noScalars;
    noScalars->CopyStructure(grid);
    bad->SetInputData(noScalars);
    window->Render();
    ZOO_CHECK(messages->Errors == 1 && messages->Last.find("No scalars") != std::string::npos,
      "a grid without scalars is refused: " + messages->Last);

    messages->Reset();
    vtkNew<vtkUnstructuredGrid> badOrder;
    badOrder->ShallowCopy(sortFilter->GetOutput());
    vtkNew<vtkIdTypeArray> order;
    order->DeepCopy(sortFilter->GetOutput()->GetFieldData()->GetArray("VisibilityOrder"));
    order->SetValue(5, order->GetNumberOfTuples() + 7);
    vtkNew<vtkFieldData> fields;
    fields->AddArray(order);
    badOrder->SetFieldData(fields);
    bad->SetInputData(badOrder);
    window->Render();
    ZOO_CHECK(messages->Errors == 1 && messages->Last.find("VisibilityOrder holds cell id") != std::string::npos,
      "an order with an id out of range is refused: " + messages->Last);

    // A presorted input whose cell refers to a point it does not have.
    messages->Reset();
    vtkNew<vtkUnstructuredGrid> badCells;
    badCells->DeepCopy(sortFilter->GetOutput());
    const vtkIdType outside = badCells->GetNumberOfPoints() + 3;
    vtkNew<vtkIdList> cellPoints;
    badCells->GetCellPoints(2, cellPoints);
    cellPoints->SetId(0, outside);
    badCells->GetCells()->ReplaceCellAtId(2, cellPoints);
    bad->SetInputData(badCells);
    window->Render();
    ZOO_CHECK(messages->Errors == 1 &&
        messages->Last.find("cell 2 (") != std::string::npos &&
        messages->Last.find(") has point id " + std::to_string(outside) + ", outside [0, " +
          std::to_string(outside - 3) + ")") != std::string::npos,
      "a presorted input with a point id out of range is refused: " + messages->Last);

    vtkNew<vtkUnstructuredGrid> empty;
    bad->SetInputData(empty);
    window->Render();
    ZOO_CHECK(messages->Warnings >= 1 && messages->Last.find("no cells") != std::string::npos,
      "an empty grid is reported: " + messages->Last);
    ZOO_CHECK(bad->GetNumberOfCellsDrawn() == 0, "nothing drawn from an empty grid");
    window->RemoveRenderer(badRenderer);
  }
  return zootest::Failures() == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
