#include "vtkZooEXRReader.h"

#include "vtkErrorCode.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <algorithm>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkZooEXRReader);

namespace
{
bool HasEXRMagic(const char* fname)
{
  std::ifstream in(fname, std::ios::binary);
  unsigned char magic[4] = { 0, 0, 0, 0 };
  in.read(reinterpret_cast<char*>(magic), 4);
  return in.gcount() == 4 && magic[0] == 0x76 && magic[1] == 0x2f && magic[2] == 0x31 &&
    magic[3] == 0x01;
}
}

//------------------------------------------------------------------------------
vtkZooEXRReader::vtkZooEXRReader()
{
  this->SetNumberOfInputPorts(0);
  this->SetNumberOfOutputPorts(1);
}

//------------------------------------------------------------------------------
vtkZooEXRReader::~vtkZooEXRReader()
{
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
int vtkZooEXRReader::CanReadFile(const char* fname)
{
  return fname && HasEXRMagic(fname) ? 3 : 0;
}

//------------------------------------------------------------------------------
bool vtkZooEXRReader::ReadExtent(int extent[6])
{
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName was set.");
    this->SetErrorCode(vtkErrorCode::NoFileNameError);
    return false;
  }
  std::ifstream probe(this->FileName, std::ios::binary);
  if (!probe)
  {
    vtkErrorMacro("Cannot open " << this->FileName << ": no such file or not readable.");
    this->SetErrorCode(vtkErrorCode::FileNotFoundError);
    return false;
  }
  probe.close();
  if (!HasEXRMagic(this->FileName))
  {
    vtkErrorMacro("Cannot read " << this->FileName << ": not an OpenEXR file.");
    this->SetErrorCode(vtkErrorCode::UnrecognizedFileTypeError);
    return false;
  }
  try
  {
    Imf::InputFile file(this->FileName);
    const Imath::Box2i& window = file.header().dataWindow();
    // Refused rather than guessed: a colour channel that is absent (read as 0 it would pass for
    // black) or holds integers (ids or counts, with no scale to colour).
    std::string missing, integer, present;
    const char* names[4] = { "R", "G", "B", "A" };
    for (int c = 0; c < 4; ++c)
    {
      const Imf::Channel* channel = file.header().channels().findChannel(names[c]);
      if (!channel && c < 3)
      {
        missing += missing.empty() ? names[c] : std::string(", ") + names[c];
      }
      else if (channel && channel->type == Imf::UINT)
      {
        integer += integer.empty() ? names[c] : std::string(", ") + names[c];
      }
    }
    for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it)
    {
      present += (present.empty() ? "" : " ") + std::string(it.name());
    }
    const long long w = static_cast<long long>(window.max.x) - window.min.x + 1;
    const long long h = static_cast<long long>(window.max.y) - window.min.y + 1;
    if (!missing.empty())
    {
      vtkErrorMacro("Cannot read " << this->FileName << ": channel " << missing
                                   << " missing (the file has: "
                                   << (present.empty() ? "none" : present) << ").");
      this->SetErrorCode(vtkErrorCode::FileFormatError);
      return false;
    }
    if (!integer.empty())
    {
      vtkErrorMacro("Cannot read " << this->FileName << ": channel " << integer
                                   << " holds unsigned integers (UINT), not colours (HALF or "
                                      "FLOAT are read).");
      this->SetErrorCode(vtkErrorCode::FileFormatError);
      return false;
    }
    if (w <= 0 || h <= 0 || w * h > (1LL << 28))
    {
      vtkErrorMacro("Cannot read " << this->FileName << ": data window " << w << " x " << h
                                   << " (1 to 2^28 pixels are read).");
      this->SetErrorCode(vtkErrorCode::FileFormatError);
      return false;
    }
    extent[0] = 0;
    extent[1] = window.max.x - window.min.x;
    extent[2] = 0;
    extent[3] = window.max.y - window.min.y;
    extent[4] = 0;
    extent[5] = 0;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Cannot read " << this->FileName << ": " << e.what());
    this->SetErrorCode(vtkErrorCode::FileFormatError);
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
int vtkZooEXRReader::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  this->SetErrorCode(vtkErrorCode::NoError);
  int extent[6] = { 0, -1, 0, -1, 0, -1 };
  this->HeaderValid = this->ReadExtent(extent);
  if (!this->HeaderValid)
  {
    // An empty extent rather than a failure: a 0 here would add the executive's own error.
    std::fill_n(extent, 6, 0);
    extent[1] = extent[3] = extent[5] = -1;
  }
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  double spacing[3] = { 1.0, 1.0, 1.0 };
  double origin[3] = { 0.0, 0.0, 0.0 };
  outInfo->Set(vtkDataObject::SPACING(), spacing, 3);
  outInfo->Set(vtkDataObject::ORIGIN(), origin, 3);
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_FLOAT, 4);
  return 1;
}

//------------------------------------------------------------------------------
int vtkZooEXRReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkImageData* output = vtkImageData::GetData(outputVector);
  output->Initialize();
  if (!this->HeaderValid)
  {
    return 1;
  }
  try
  {
    Imf::InputFile file(this->FileName);
    const Imath::Box2i& window = file.header().dataWindow();
    const int w = window.max.x - window.min.x + 1;
    const int h = window.max.y - window.min.y + 1;
    const std::size_t rowValues = static_cast<std::size_t>(w) * 4;
    std::vector<float> topDown(rowValues * h);

    // Slice::Make places the buffer's first value at the data window's corner.
    const char* names[4] = { "R", "G", "B", "A" };
    Imf::FrameBuffer frameBuffer;
    for (int c = 0; c < 4; ++c)
    {
      frameBuffer.insert(names[c],
        Imf::Slice::Make(Imf::FLOAT, topDown.data() + c, window, 4 * sizeof(float),
          rowValues * sizeof(float), 1, 1, c == 3 ? 1.0 : 0.0));
    }
    file.setFrameBuffer(frameBuffer);
    file.readPixels(window.min.y, window.max.y);

    vtkNew<vtkFloatArray> scalars;
    scalars->SetName("RGBA");
    scalars->SetNumberOfComponents(4);
    scalars->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
    float* out = scalars->GetPointer(0);
    for (int y = 0; y < h; ++y)
    {
      std::copy_n(topDown.data() + rowValues * (h - 1 - y), rowValues, out + rowValues * y);
    }
    output->SetExtent(0, w - 1, 0, h - 1, 0, 0);
    output->SetSpacing(1.0, 1.0, 1.0);
    output->SetOrigin(0.0, 0.0, 0.0);
    output->GetPointData()->SetScalars(scalars);
  }
  catch (const std::exception& e)
  {
    output->Initialize();
    vtkErrorMacro("Cannot read " << this->FileName << " (truncated or corrupt?): " << e.what());
    this->SetErrorCode(vtkErrorCode::PrematureEndOfFileError);
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkZooEXRReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}
