#include "vtkZooImageComparison.h"

#include "vtkCommand.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedShortArray.h"
#include "vtkZooEXRReader.h"

#include "zooImageMetrics.h"
#include "zooImageRGBA.h"
#include "zooPNGDecode.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkZooImageComparison);

namespace
{
// The bytes of a file of at most 1 GiB; false with `why`.
bool ReadWholeFile(const std::string& path, std::string& bytes, std::string& why)
{
  std::ifstream in(path, std::ios::binary);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (!in || size < 0)
  {
    why = "cannot read it (not a regular file?)";
    return false;
  }
  if (size > (std::streamoff(1) << 30))
  {
    why = "larger than 1 GiB";
    return false;
  }
  bytes.resize(static_cast<std::size_t>(size));
  in.seekg(0);
  in.read(&bytes[0], size);
  if (in.gcount() != size)
  {
    why = "reading it failed";
    return false;
  }
  return true;
}

// Keeps the first error message of a reader instead of letting VTK print it.
class ErrorCatcher : public vtkCommand
{
public:
  static ErrorCatcher* New() { return new ErrorCatcher; }
  void Execute(vtkObject*, unsigned long, void* callData) override
  {
    if (this->Message.empty() && callData)
    {
      this->Message = static_cast<const char*>(callData);
    }
  }
  std::string Message;
};

std::string FirstLine(std::string text)
{
  // VTK's messages begin with "ERROR: In file, line N\nclass (address): what".
  const std::size_t colon = text.find("): ");
  if (colon != std::string::npos)
  {
    text = text.substr(colon + 3);
  }
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
  {
    text.pop_back();
  }
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

std::string DimensionsText(const int dims[3])
{
  std::ostringstream text;
  text << dims[0] << "x" << dims[1];
  if (dims[2] != 1)
  {
    text << "x" << dims[2];
  }
  return text.str();
}
}

//------------------------------------------------------------------------------
vtkZooImageComparison::vtkZooImageComparison()
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(1);
}

//------------------------------------------------------------------------------
vtkZooImageComparison::~vtkZooImageComparison() = default;

//------------------------------------------------------------------------------
int vtkZooImageComparison::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

//------------------------------------------------------------------------------
void vtkZooImageComparison::ResetMetrics()
{
  this->Valid = false;
  this->RMSE = 0.0;
  this->MaxAbsError = 0.0;
  this->PSNR = 0.0;
  this->PixelsOff = 0;
  this->NumberOfPixels = 0;
  this->NaNPixels = 0;
  this->MaxErrorPixel[0] = -1;
  this->MaxErrorPixel[1] = -1;
}

//------------------------------------------------------------------------------
int vtkZooImageComparison::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  if (inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(),
      inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
  }
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_FLOAT, 4);
  return 1;
}

//------------------------------------------------------------------------------
int vtkZooImageComparison::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // Metrics are over whole images, whatever piece of the difference is asked for.
  for (int port = 0; port < 2; ++port)
  {
    vtkInformation* inInfo = inputVector[port]->GetInformationObject(0);
    if (inInfo && inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    {
      inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
        inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
    }
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkZooImageComparison::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  this->ResetMetrics();
  vtkImageData* test = vtkImageData::GetData(inputVector[0]);
  vtkImageData* reference = vtkImageData::GetData(inputVector[1]);
  vtkImageData* output = vtkImageData::GetData(outputVector);
  output->Initialize();
  // Errors leave Valid false and return 1: a 0 would add the executive's own error message.
  if (!test || !reference)
  {
    vtkErrorMacro("Both a test image (port 0) and a reference image (port 1) are needed.");
    return 1;
  }
  int testDims[3];
  int referenceDims[3];
  test->GetDimensions(testDims);
  reference->GetDimensions(referenceDims);
  if (!std::equal(testDims, testDims + 3, referenceDims))
  {
    vtkErrorMacro("Image sizes differ: test image is " << DimensionsText(testDims)
                                                       << ", reference image is "
                                                       << DimensionsText(referenceDims) << ".");
    return 1;
  }
  std::vector<float> testRGBA;
  std::vector<float> referenceRGBA;
  std::string why;
  if (!zoo::ImageToRGBA(test, testRGBA, why))
  {
    vtkErrorMacro("Cannot compare the test image: " << why << ".");
    return 1;
  }
  if (!zoo::ImageToRGBA(reference, referenceRGBA, why))
  {
    vtkErrorMacro("Cannot compare the reference image: " << why << ".");
    return 1;
  }

  const std::size_t n = testRGBA.size() / 4;
  vtkNew<vtkFloatArray> diff;
  diff->SetName("AbsoluteDifference");
  diff->SetNumberOfComponents(4);
  diff->SetNumberOfTuples(static_cast<vtkIdType>(n));
  const zoo::ImageMetrics m = zoo::ComputeImageMetrics(
    testRGBA.data(), referenceRGBA.data(), n, this->Threshold, diff->GetPointer(0));

  this->Valid = true;
  this->RMSE = m.RMSE;
  this->MaxAbsError = m.MaxAbsError;
  this->PSNR = m.PSNR;
  this->PixelsOff = static_cast<vtkIdType>(m.PixelsOff);
  this->NumberOfPixels = static_cast<vtkIdType>(m.NumberOfPixels);
  this->NaNPixels = static_cast<vtkIdType>(m.NaNPixels);
  if (m.MaxErrorIndex >= 0)
  {
    this->MaxErrorPixel[0] = static_cast<int>(m.MaxErrorIndex % testDims[0]);
    this->MaxErrorPixel[1] = static_cast<int>((m.MaxErrorIndex / testDims[0]) % testDims[1]);
  }

  output->SetExtent(test->GetExtent());
  output->SetOrigin(test->GetOrigin());
  output->SetSpacing(test->GetSpacing());
  output->GetPointData()->SetScalars(diff);
  return 1;
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkImageData> vtkZooImageComparison::ReadImage(
  const char* path, std::string* error)
{
  std::string message;
  vtkSmartPointer<vtkImageData> image;
  const std::string name = path ? path : "";
  std::string extension;
  const std::size_t dot = name.rfind('.');
  if (dot != std::string::npos)
  {
    extension = name.substr(dot);
    std::transform(extension.begin(), extension.end(), extension.begin(),
      [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  }
  vtkSmartPointer<vtkImageAlgorithm> reader;
  if (name.empty())
  {
    message = "no image file name given";
  }
  else if (!std::ifstream(name, std::ios::binary))
  {
    message = "cannot open " + name + ": no such file or not readable";
  }
  else if (extension == ".exr")
  {
    vtkNew<vtkZooEXRReader> exr;
    exr->SetFileName(name.c_str());
    reader = exr;
  }
  else if (extension == ".png")
  {
    // Decoded here, not by vtkPNGReader, which crashes on a truncated file (zooPNGDecode.h).
    std::string why;
    std::string bytes;
    zoo::PNGImage png;
    if (!ReadWholeFile(name, bytes, why) || !zoo::DecodePNG(bytes, png, why))
    {
      message = "cannot read " + name + ": " + why;
    }
    else
    {
      vtkSmartPointer<vtkDataArray> pixels;
      if (png.BitDepth == 16)
      {
        pixels = vtkSmartPointer<vtkUnsignedShortArray>::New();
      }
      else
      {
        pixels = vtkSmartPointer<vtkUnsignedCharArray>::New();
      }
      pixels->SetName("PNGImage");
      pixels->SetNumberOfComponents(png.Channels);
      pixels->SetNumberOfTuples(static_cast<vtkIdType>(png.Width) * png.Height);
      std::memcpy(pixels->GetVoidPointer(0), png.Pixels.data(), png.Pixels.size());
      image = vtkSmartPointer<vtkImageData>::New();
      image->SetDimensions(png.Width, png.Height, 1);
      image->GetPointData()->SetScalars(pixels);
    }
  }
  else
  {
    message = "cannot read " + name + ": unknown image type (.exr and .png are read)";
  }

  if (reader && message.empty())
  {
    vtkNew<ErrorCatcher> catcher;
    reader->AddObserver(vtkCommand::ErrorEvent, catcher);
    reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, catcher);
    reader->Update();
    image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
    int dims[3] = { 0, 0, 0 };
    if (image)
    {
      image->GetDimensions(dims);
    }
    if (!catcher->Message.empty())
    {
      message = FirstLine(catcher->Message);
    }
    else if (!image || dims[0] * dims[1] * dims[2] <= 0 || !image->GetPointData()->GetScalars())
    {
      message = "cannot read " + name + ": empty image";
    }
  }
  if (!message.empty())
  {
    image = nullptr;
  }
  if (error)
  {
    *error = message;
  }
  return image;
}

//------------------------------------------------------------------------------
void vtkZooImageComparison::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Threshold: " << this->Threshold << "\n";
  os << indent << "Valid: " << this->Valid << "\n";
  os << indent << "RMSE: " << this->RMSE << "\n";
  os << indent << "MaxAbsError: " << this->MaxAbsError << "\n";
  os << indent << "PSNR: " << this->PSNR << "\n";
  os << indent << "PixelsOff: " << this->PixelsOff << "\n";
  os << indent << "NumberOfPixels: " << this->NumberOfPixels << "\n";
  os << indent << "NaNPixels: " << this->NaNPixels << "\n";
  os << indent << "MaxErrorPixel: " << this->MaxErrorPixel[0] << ", " << this->MaxErrorPixel[1]
     << "\n";
}
