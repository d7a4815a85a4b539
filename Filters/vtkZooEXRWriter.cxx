#include "vtkZooEXRWriter.h"

#include "vtkDataArray.h"
#include "vtkErrorCode.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"

#include "zooAtomicFile.h"
#include "zooImageRGBA.h"

#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfStdIO.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkZooEXRWriter);

//------------------------------------------------------------------------------
vtkZooEXRWriter::vtkZooEXRWriter()
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(0);
}

//------------------------------------------------------------------------------
vtkZooEXRWriter::~vtkZooEXRWriter()
{
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
int vtkZooEXRWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

//------------------------------------------------------------------------------
int vtkZooEXRWriter::Write()
{
  this->SetErrorCode(vtkErrorCode::NoError);
  if (!this->WriteToMemory && (!this->FileName || !*this->FileName))
  {
    vtkErrorMacro("Write: no FileName was set.");
    this->SetErrorCode(vtkErrorCode::NoFileNameError);
    return 0;
  }
  if (this->GetNumberOfInputConnections(0) < 1)
  {
    vtkErrorMacro("Write: no input image to write to "
      << (this->WriteToMemory ? "memory" : this->FileName) << ".");
    this->SetErrorCode(vtkErrorCode::UserError);
    return 0;
  }
  // A writer has no output to make the pipeline stale: force RequestData to run again.
  this->Modified();
  this->Update();
  return this->GetErrorCode() == vtkErrorCode::NoError ? 1 : 0;
}

//------------------------------------------------------------------------------
int vtkZooEXRWriter::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector*)
{
  // No output to describe.
  return 1;
}

//------------------------------------------------------------------------------
int vtkZooEXRWriter::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  if (inInfo && inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
      inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkZooEXRWriter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  if (!input)
  {
    vtkErrorMacro("Write: no input image to write to "
      << (this->WriteToMemory ? "memory" : this->FileName) << ".");
    this->SetErrorCode(vtkErrorCode::UserError);
    return 1;
  }
  // Errors are reported through ErrorCode: a 0 here would add the executive's own error.
  this->WriteImage(input);
  return 1;
}

//------------------------------------------------------------------------------
bool vtkZooEXRWriter::WriteImage(vtkImageData* image)
{
  const std::string finalName = this->WriteToMemory ? "memory" : this->FileName;
  int dims[3];
  image->GetDimensions(dims);
  if (dims[0] <= 0 || dims[1] <= 0 || dims[2] <= 0)
  {
    vtkErrorMacro("Cannot write " << finalName << ": the input image has an empty extent.");
    this->SetErrorCode(vtkErrorCode::UserError);
    return false;
  }
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  const int type = scalars ? scalars->GetDataType() : VTK_VOID;
  if (type != VTK_FLOAT && type != VTK_DOUBLE && type != VTK_UNSIGNED_CHAR)
  {
    vtkErrorMacro("Cannot write " << finalName << ": unsupported scalar type "
                                  << (scalars ? scalars->GetDataTypeAsString() : "(no scalars)")
                                  << " (float, double and unsigned char are supported).");
    this->SetErrorCode(vtkErrorCode::FileFormatError);
    return false;
  }
  std::vector<float> rgba;
  std::string why;
  if (!zoo::ImageToRGBA(image, rgba, why))
  {
    vtkErrorMacro("Cannot write " << finalName << ": " << why << ".");
    this->SetErrorCode(vtkErrorCode::FileFormatError);
    return false;
  }

  // EXR rows run top to bottom: flip the first slice into a top-down buffer.
  const int w = dims[0];
  const int h = dims[1];
  const std::size_t rowValues = static_cast<std::size_t>(w) * 4;
  std::vector<float> topDown(rowValues * h);
  for (int y = 0; y < h; ++y)
  {
    std::copy_n(rgba.data() + rowValues * (h - 1 - y), rowValues, topDown.data() + rowValues * y);
  }

  // Encoded in memory (OpenEXR's own file output does not report a failed last flush), then
  // written beside the target under a temporary name and renamed over it when complete (see
  // zooAtomicFile.h): a failure never leaves a partial file, nor touches the old one.
  zoo::AtomicFile target;
  if (!this->WriteToMemory && !zoo::PrepareAtomicFile(finalName, target, why))
  {
    vtkErrorMacro("Cannot write " << finalName << ": " << why << ".");
    this->SetErrorCode(vtkErrorCode::CannotOpenFileError);
    return false;
  }
  std::string bytes;
  try
  {
    Imf::Header header(w, h);
    header.compression() = Imf::ZIP_COMPRESSION;
    const char* names[4] = { "R", "G", "B", "A" };
    Imf::FrameBuffer frameBuffer;
    for (int c = 0; c < 4; ++c)
    {
      header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
      frameBuffer.insert(names[c],
        Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(topDown.data() + c), 4 * sizeof(float),
          rowValues * sizeof(float)));
    }
    Imf::StdOSStream stream;
    {
      Imf::OutputFile file(stream, header);
      file.setFrameBuffer(frameBuffer);
      file.writePixels(h);
    } // the file's destructor writes the line offset table
    bytes = stream.str();
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Cannot write " << finalName << ": encoding failed: " << e.what());
    this->SetErrorCode(vtkErrorCode::UnknownError);
    return false;
  }
  if (this->WriteToMemory)
  {
    this->Result = vtkSmartPointer<vtkUnsignedCharArray>::New();
    this->Result->SetNumberOfValues(static_cast<vtkIdType>(bytes.size()));
    std::copy(bytes.begin(), bytes.end(), this->Result->GetPointer(0));
    return true;
  }
  if (!zoo::WriteWholeFile(target.Temp, bytes.data(), bytes.size(), why))
  {
    std::remove(target.Temp.c_str());
    vtkErrorMacro("Cannot write " << finalName << ": " << why << ".");
    this->SetErrorCode(vtkErrorCode::OutOfDiskSpaceError);
    return false;
  }
  if (!zoo::CommitAtomicFile(target, why))
  {
    vtkErrorMacro("Cannot write " << finalName << ": " << why << ".");
    this->SetErrorCode(vtkErrorCode::CannotOpenFileError);
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
vtkUnsignedCharArray* vtkZooEXRWriter::GetResult()
{
  return this->Result;
}

//------------------------------------------------------------------------------
void vtkZooEXRWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "WriteToMemory: " << this->WriteToMemory << "\n";
}
