/**
 * @class   vtkZooEXRWriter
 * @brief   Writes a vtkImageData as a lossless float RGBA OpenEXR file.
 *
 * vtkZooEXRWriter writes the point scalars of its input (float, double or unsigned char, 1 to 4
 * components) as an OpenEXR scan-line file with 32-bit FLOAT channels R, G, B, A and ZIP
 * (lossless) compression. Values are linear premultiplied colours, written unclamped: float input
 * goes out bit for bit (NaN and Inf included), double is rounded to float, unsigned char is
 * divided by 255. 1 component is grey with A = 1, 2 are grey + alpha, 3 are RGB with A = 1.
 *
 * VTK's row 0 is the bottom row and EXR's is the top one: rows are flipped, so an EXR viewer
 * shows the image upright and vtkZooEXRReader gives back the same image. Only the first slice
 * (z) of a volume is written.
 *
 * The file is encoded in memory, then written under a temporary name in the same folder (every
 * write checked), flushed to the disk and renamed on success, so a failed write leaves no partial file and the old file as it was. A symbolic
 * link's target is replaced (the link stays); a FileName that exists and is not a regular file
 * (a device, a folder) is refused. Errors set GetErrorCode() (vtkErrorCode).
 *
 * @sa vtkZooEXRReader vtkZooImageComparison vtkPNGWriter
 */
#ifndef vtkZooEXRWriter_h
#define vtkZooEXRWriter_h

#include "vtkImageAlgorithm.h"
#include "vtkSmartPointer.h"           // For vtkSmartPointer
#include "vtkZooVolumeFiltersModule.h" // For export macro

#if defined(VTK_ABI_NAMESPACE_BEGIN)
VTK_ABI_NAMESPACE_BEGIN
#endif
class vtkImageData;
class vtkUnsignedCharArray;
#if defined(VTK_ABI_NAMESPACE_BEGIN)
VTK_ABI_NAMESPACE_END
#endif

class VTKZOOVOLUMEFILTERS_EXPORT vtkZooEXRWriter : public vtkImageAlgorithm
{
public:
  static vtkZooEXRWriter* New();
  vtkTypeMacro(vtkZooEXRWriter, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Name of the file to write (usually ending in .exr).
   */
  vtkSetFilePathMacro(FileName);
  vtkGetFilePathMacro(FileName);
  ///@}

  ///@{
  /**
   * When on, Write() encodes the image into GetResult() instead of a file (FileName is then not
   * needed), as vtkPNGWriter's WriteToMemory: for a caller that writes the bytes itself, or keeps
   * several outputs to replace together. Off by default.
   */
  vtkSetMacro(WriteToMemory, bool);
  vtkGetMacro(WriteToMemory, bool);
  vtkBooleanMacro(WriteToMemory, bool);
  ///@}

  /**
   * The encoded file of the last successful Write() with WriteToMemory on (else null or stale).
   */
  vtkUnsignedCharArray* GetResult();

  /**
   * Writes the file (or, with WriteToMemory, GetResult()). Returns 1 on success, 0 on failure
   * (see GetErrorCode()).
   */
  virtual int Write();

protected:
  vtkZooEXRWriter();
  ~vtkZooEXRWriter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestUpdateExtent(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  // Writes @p image, returns false after reporting an error.
  bool WriteImage(vtkImageData* image);

  char* FileName = nullptr;
  bool WriteToMemory = false;
  vtkSmartPointer<vtkUnsignedCharArray> Result;

private:
  vtkZooEXRWriter(const vtkZooEXRWriter&) = delete;
  void operator=(const vtkZooEXRWriter&) = delete;
};

#endif
