/**
 * @class   vtkZooRenderCapture
 * @brief   Reads a rendered window back as float premultiplied RGBA and writes it out.
 *
 * Render the volume into a window whose background is transparent black (renderer background
 * 0, 0, 0 with background alpha 0, window AlphaBitPlanes on); Capture() then reads the window's
 * RGBA as float into a vtkImageData with one 4-component float point array "RGBA": the volume
 * alone, premultiplied, over transparent black. CompositeOver() turns such an image into 8-bit RGB
 * over an opaque background colour (for PNG), WriteEXR() writes the captured image as an OpenEXR
 * file through vtkZooEXRWriter, NonBackgroundFraction() measures how much of an image is not
 * empty (every image test asserts it is not blank: a broken GL context gives a black image).
 *
 * @sa vtkZooEXRWriter vtkRenderWindow::GetRGBAPixelData
 */

#ifndef vtkZooRenderCapture_h
#define vtkZooRenderCapture_h

#include "vtkObject.h"
#include "vtkSmartPointer.h"             // For vtkSmartPointer
#include "vtkZooVolumeRenderingModule.h" // For export macro

#if defined(VTK_ABI_NAMESPACE_BEGIN)
VTK_ABI_NAMESPACE_BEGIN
#endif
class vtkImageData;
class vtkRenderWindow;
#if defined(VTK_ABI_NAMESPACE_BEGIN)
VTK_ABI_NAMESPACE_END
#endif

class VTKZOOVOLUMERENDERING_EXPORT vtkZooRenderCapture : public vtkObject
{
public:
  static vtkZooRenderCapture* New();
  vtkTypeMacro(vtkZooRenderCapture, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Reads the (already rendered) window's back buffer as float RGBA into the held image and
   * returns it (owned by this object; valid until the next Capture()). Returns nullptr with an
   * error when the window is null, has no size or the read fails.
   */
  vtkImageData* Capture(vtkRenderWindow* window);

  /**
   * The image of the last Capture(), or nullptr.
   */
  vtkImageData* GetImage();

  /**
   * Composites a premultiplied float RGBA image over an opaque background: C + (1 - A) bg,
   * clamped to [0, 1] and rounded to unsigned char RGB (array "RGB"). Returns nullptr when the
   * input is not a float 4-component image.
   */
  static vtkSmartPointer<vtkImageData> CompositeOver(
    vtkImageData* premultipliedRGBA, const double background[3]);

  /**
   * Writes the last captured image to an OpenEXR file (float RGBA, premultiplied). Returns false
   * with an error when there is no image or the writer fails.
   */
  bool WriteEXR(const char* fileName);

  /**
   * Fraction of the pixels of @a image (any scalar type, any number of components) where some
   * component exceeds @a threshold. For float RGBA captures use a small threshold such as 1e-4;
   * for 8-bit images compare with a background instead (see the overload).
   */
  static double NonBackgroundFraction(vtkImageData* image, double threshold);

  /**
   * Fraction of the pixels of @a image whose first three components differ from @a background
   * (given in the image's own units, e.g. 0..255 for unsigned char) by more than @a threshold.
   */
  static double NonBackgroundFraction(
    vtkImageData* image, const double background[3], double threshold);

protected:
  vtkZooRenderCapture();
  ~vtkZooRenderCapture() override;

private:
  vtkZooRenderCapture(const vtkZooRenderCapture&) = delete;
  void operator=(const vtkZooRenderCapture&) = delete;

  vtkSmartPointer<vtkImageData> Image;
};

#endif
