// A real mesh (vtk_post_tet.vtu) volume-rendered by VTK's Bunyk ray caster through the headless
// window, with ZooVolume's default transfer function: the float capture must not be blank, must
// survive an EXR round trip bit for bit, its PNG composite must match the 8-bit window image, and
// the window image must match the baseline.
#include "vtkCamera.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkRegressionTestImage.h"
#include "vtkRenderer.h"
#include "vtkTestUtilities.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridLinearRayIntegrator.h"
#include "vtkUnstructuredGridVolumeRayCastMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtkZooEXRReader.h"
#include "vtkZooImageComparison.h"
#include "vtkZooOSMesaRenderWindow.h"
#include "vtkZooRenderCapture.h"
#include "vtkZooTransferFunction.h"

#include "zooTestSupport.h"

#include <cstdlib>
#include <iostream>
#include <string>

int TestZooCaptureVolume(int argc, char* argv[])
{
  char* meshPath = vtkTestUtilities::ExpandDataFileName(argc, argv, "vtk_post_tet.vtu");
  char* tempDir = vtkTestUtilities::GetArgOrEnvOrDefault("-T", argc, argv, "VTK_TEMP_DIR", ".");
  const std::string temp = tempDir;
  delete[] tempDir;
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(meshPath);
  delete[] meshPath;
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  grid->GetPointData()->SetActiveScalars("Pressure");
  ZOO_CHECK(grid->GetNumberOfCells() == 8750);
  double range[2];
  grid->GetPointData()->GetScalars()->GetRange(range);

  vtkNew<vtkZooTransferFunction> transfer;
  transfer->SetDefault();
  transfer->SetUnitDistance(vtkZooTransferFunction::DefaultUnitDistance(grid->GetBounds()));
  vtkNew<vtkVolumeProperty> property;
  transfer->Apply(property, range, true);

  vtkNew<vtkUnstructuredGridVolumeRayCastMapper> mapper;
  mapper->SetInputData(grid);
  vtkNew<vtkUnstructuredGridLinearRayIntegrator> integrator;
  mapper->SetRayIntegrator(integrator);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);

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
  window->Render();

  vtkNew<vtkZooRenderCapture> capture;
  vtkImageData* image = capture->Capture(window);
  ZOO_CHECK(image != nullptr);
  if (!image)
  {
    return EXIT_FAILURE;
  }
  const double covered = vtkZooRenderCapture::NonBackgroundFraction(image, 1e-4);
  std::cout << "non-background fraction of the float capture: " << covered << "\n";
  ZOO_CHECK(covered > 0.1);

  // The EXR keeps the float capture exactly.
  const std::string exr = temp + "/TestZooCaptureVolume.exr";
  ZOO_CHECK(capture->WriteEXR(exr.c_str()));
  vtkNew<vtkZooEXRReader> exrReader;
  exrReader->SetFileName(exr.c_str());
  exrReader->Update();
  vtkNew<vtkZooImageComparison> sameAsCapture;
  sameAsCapture->SetTestData(exrReader->GetOutput());
  sameAsCapture->SetReferenceData(image);
  sameAsCapture->Update();
  ZOO_CHECK(sameAsCapture->GetValid());
  ZOO_CHECK(sameAsCapture->GetMaxAbsError() == 0.0);

  // Compositing the capture over black reproduces the window's own 8-bit image.
  const double black[3] = { 0, 0, 0 };
  auto composite = vtkZooRenderCapture::CompositeOver(image, black);
  vtkNew<vtkUnsignedCharArray> windowPixels;
  static_cast<vtkRenderWindow*>(window)->GetPixelData(0, 0, 299, 299, 0, windowPixels.Get());
  vtkNew<vtkImageData> windowImage;
  windowImage->SetDimensions(300, 300, 1);
  windowImage->GetPointData()->SetScalars(windowPixels);
  vtkNew<vtkZooImageComparison> sameAsWindow;
  sameAsWindow->SetTestData(composite);
  sameAsWindow->SetReferenceData(windowImage);
  sameAsWindow->Update();
  std::cout << "composite vs window: max " << sameAsWindow->GetMaxAbsError() << ", pixels off "
            << sameAsWindow->GetPixelsOff() << "\n";
  ZOO_CHECK(sameAsWindow->GetValid());
  ZOO_CHECK(sameAsWindow->GetMaxAbsError() <= 1.0 / 255 + 1e-6);

  const int retVal = vtkRegressionTestImage(window);
  ZOO_CHECK(retVal != vtkRegressionTester::FAILED);
  return zootest::Failures() == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
