/**
 * @class   vtkZooEXRReader
 * @brief   Reads an OpenEXR file as a float RGBA vtkImageData.
 *
 * vtkZooEXRReader reads the first part of a scan-line or tiled OpenEXR file into a vtkImageData
 * with float point scalars of 4 components named "RGBA": channels R, G, B, A (HALF channels are
 * converted to float; a missing A reads as 1, the image is opaque, as OpenEXR's own RGBA
 * interface reads it). A file without R, G or B, with a UINT colour channel (integers have no
 * scale to colour) or with a data window of more than 2^28 pixels is refused. The extent
 * is 0..w-1 x 0..h-1 x 0..0 where w x h is the data window; rows are flipped so that row 0 is the
 * bottom row, as in VTK (the inverse of vtkZooEXRWriter).
 *
 * RequestInformation reads only the header, so the extent and scalar type are known without
 * reading pixels. A missing, non-EXR, truncated or corrupt file gives an error, an empty output
 * and GetErrorCode() set (vtkErrorCode).
 *
 * @sa vtkZooEXRWriter vtkZooImageComparison vtkPNGReader
 */
#ifndef vtkZooEXRReader_h
#define vtkZooEXRReader_h

#include "vtkImageAlgorithm.h"
#include "vtkZooVolumeFiltersModule.h" // For export macro

class VTKZOOVOLUMEFILTERS_EXPORT vtkZooEXRReader : public vtkImageAlgorithm
{
public:
  static vtkZooEXRReader* New();
  vtkTypeMacro(vtkZooEXRReader, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Name of the file to read.
   */
  vtkSetFilePathMacro(FileName);
  vtkGetFilePathMacro(FileName);
  ///@}

  /**
   * Returns 3 when @p fname starts with the OpenEXR magic number (0x76 0x2f 0x31 0x01), else 0.
   */
  virtual int CanReadFile(VTK_FILEPATH const char* fname);

  /**
   * The extensions this reader reads: ".exr".
   */
  virtual const char* GetFileExtensions() { return ".exr"; }

  /**
   * A name for the format: "OpenEXR".
   */
  virtual const char* GetDescriptiveName() { return "OpenEXR"; }

protected:
  vtkZooEXRReader();
  ~vtkZooEXRReader() override;

  int RequestInformation(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  // Checks the file and reads its data window into @p extent; reports errors and returns false.
  bool ReadExtent(int extent[6]);

  char* FileName = nullptr;
  // Set by RequestInformation: false when the header could not be read.
  bool HeaderValid = false;

private:
  vtkZooEXRReader(const vtkZooEXRReader&) = delete;
  void operator=(const vtkZooEXRReader&) = delete;
};

#endif
