/**
 * @class   vtkZooImageComparison
 * @brief   Compares a test image with a reference image: RMSE, max error, PSNR, pixels off.
 *
 * The one image comparison of ZooVolume. Input port 0 is the test image, port 1 the reference;
 * both are vtkImageData with point scalars of 1 to 4 components of any numeric type, read as
 * premultiplied RGBA floats (unsigned char divided by 255; 1 component = grey with A = 1,
 * 2 = grey + alpha, 3 = RGB with A = 1). Both must have the same dimensions.
 *
 * The metrics, over all channels of all pixels:
 * - RMSE: root of the mean squared difference;
 * - MaxAbsError and MaxErrorPixel, the (x, y) index from the bottom-left of the first pixel
 *   reaching it (x, y of its slice for a volume);
 * - PSNR in dB with peak 1.0: 10 log10(1 / MSE), +inf when the images are identical;
 * - PixelsOff: pixels where any channel differs by more than Threshold (default 1/255);
 * - NumberOfPixels.
 *
 * NaN handling: a pixel where either image has a NaN in any channel is counted in NaNPixels and
 * left out of RMSE, MaxAbsError, PSNR and PixelsOff. Equal infinities differ by 0.
 *
 * The output is the per-channel absolute difference, a float RGBA image named "AbsoluteDifference"
 * (NaN where either input is NaN). When the inputs cannot be compared (different sizes, no
 * scalars) an error names the reason, GetValid() is false and the output is empty.
 *
 * ReadImage() reads an .exr (vtkZooEXRReader) or .png file for tools that compare files, such as
 * zoo-compare. 8-bit PNG samples count as value/255, 16-bit ones as value/65535.
 *
 * @sa vtkZooEXRReader vtkZooEXRWriter
 */
#ifndef vtkZooImageComparison_h
#define vtkZooImageComparison_h

#include "vtkImageAlgorithm.h"
#include "vtkSmartPointer.h"           // For vtkSmartPointer
#include "vtkZooVolumeFiltersModule.h" // For export macro

#include <string> // For std::string

#if defined(VTK_ABI_NAMESPACE_BEGIN)
VTK_ABI_NAMESPACE_BEGIN
#endif
class vtkImageData;
#if defined(VTK_ABI_NAMESPACE_BEGIN)
VTK_ABI_NAMESPACE_END
#endif

class VTKZOOVOLUMEFILTERS_EXPORT vtkZooImageComparison : public vtkImageAlgorithm
{
public:
  static vtkZooImageComparison* New();
  vtkTypeMacro(vtkZooImageComparison, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Convenience: the test image (port 0) and the reference image (port 1).
   */
  void SetTestData(vtkDataObject* image) { this->SetInputData(0, image); }
  void SetReferenceData(vtkDataObject* image) { this->SetInputData(1, image); }
  void SetReferenceConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }
  ///@}

  ///@{
  /**
   * A pixel is off when any channel differs by more than Threshold. Default 1/255.
   */
  vtkSetClampMacro(Threshold, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(Threshold, double);
  ///@}

  ///@{
  /**
   * The metrics of the last update (see the class description). Valid is false when the last
   * update could not compare the images; the other values are then 0.
   */
  vtkGetMacro(Valid, bool);
  vtkGetMacro(RMSE, double);
  vtkGetMacro(MaxAbsError, double);
  vtkGetMacro(PSNR, double);
  vtkGetMacro(PixelsOff, vtkIdType);
  vtkGetMacro(NumberOfPixels, vtkIdType);
  vtkGetMacro(NaNPixels, vtkIdType);
  vtkGetVector2Macro(MaxErrorPixel, int);
  ///@}

  /**
   * Reads an image file: .exr through vtkZooEXRReader, .png through libpng (chosen by extension,
   * case-insensitive; not vtkPNGReader, which crashes on a truncated file). A PNG comes out as
   * unsigned char or, when 16-bit, unsigned short scalars. Returns nullptr with a one-line reason
   * in @p error (when not null) if the file is missing, of another type, truncated, corrupt or
   * unreadable; nothing is printed.
   */
  VTK_WRAPEXCLUDE static vtkSmartPointer<vtkImageData> ReadImage(
    const char* path, std::string* error);

protected:
  vtkZooImageComparison();
  ~vtkZooImageComparison() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestUpdateExtent(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  void ResetMetrics();

  double Threshold = 1.0 / 255.0;
  bool Valid = false;
  double RMSE = 0.0;
  double MaxAbsError = 0.0;
  double PSNR = 0.0;
  vtkIdType PixelsOff = 0;
  vtkIdType NumberOfPixels = 0;
  vtkIdType NaNPixels = 0;
  int MaxErrorPixel[2] = { -1, -1 };

private:
  vtkZooImageComparison(const vtkZooImageComparison&) = delete;
  void operator=(const vtkZooImageComparison&) = delete;
};

#endif
