#include "vtkZooEXRWriter.h"

#include "vtkDataArray.h"
#include "vtkErrorCode.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include "zooImageRGBA.h"

#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>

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
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("Write: no FileName was set.");
    this->SetErrorCode(vtkErrorCode::NoFileNameError);
    return 0;
  }
  if (this->GetNumberOfInputConnections(0) < 1)
  {
    vtkErrorMacro("Write: no input image to write to " << this->FileName << ".");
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
    vtkErrorMacro("Write: no input image to write to " << this->FileName << ".");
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
  int dims[3];
  image->GetDimensions(dims);
  if (dims[0] <= 0 || dims[1] <= 0 || dims[2] <= 0)
  {
    vtkErrorMacro("Cannot write " << this->FileName << ": the input image has an empty extent.");
    this->SetErrorCode(vtkErrorCode::UserError);
    return false;
  }
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  const int type = scalars ? scalars->GetDataType() : VTK_VOID;
  if (type != VTK_FLOAT && type != VTK_DOUBLE && type != VTK_UNSIGNED_CHAR)
  {
    vtkErrorMacro("Cannot write " << this->FileName << ": unsupported scalar type "
                                  << (scalars ? scalars->GetDataTypeAsString() : "(no scalars)")
                                  << " (float, double and unsigned char are supported).");
    this->SetErrorCode(vtkErrorCode::FileFormatError);
    return false;
  }
  std::vector<float> rgba;
  std::string why;
  if (!zoo::ImageToRGBA(image, rgba, why))
  {
    vtkErrorMacro("Cannot write " << this->FileName << ": " << why << ".");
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

  // Write under a temporary name so a failure never leaves a partial file under the real one.
  const std::string finalName = this->FileName;
  const std::string tempName = finalName + ".partial";
  bool opened = false;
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
    Imf::OutputFile file(tempName.c_str(), header);
    opened = true;
    file.setFrameBuffer(frameBuffer);
    file.writePixels(h);
  }
  catch (const std::exception& e)
  {
    std::remove(tempName.c_str());
    if (opened)
    {
      vtkErrorMacro("Cannot write " << finalName << ": " << e.what());
      this->SetErrorCode(vtkErrorCode::OutOfDiskSpaceError);
    }
    else
    {
      vtkErrorMacro("Cannot open " << finalName << " for writing: " << e.what());
      this->SetErrorCode(vtkErrorCode::CannotOpenFileError);
    }
    return false;
  }
  if (std::rename(tempName.c_str(), finalName.c_str()) != 0)
  {
    std::remove(tempName.c_str());
    vtkErrorMacro("Cannot write " << finalName << ": renaming " << tempName << " failed.");
    this->SetErrorCode(vtkErrorCode::CannotOpenFileError);
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkZooEXRWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}
