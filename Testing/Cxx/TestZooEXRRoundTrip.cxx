// Writes images through vtkZooEXRWriter, reads them back through vtkZooEXRReader and checks the
// float data bit for bit (NaN, Inf, denormals, negative and > 1 values included), the input
// conversions (3 components, grey, unsigned char, double) and the orientation against a small
// EXR file built by hand here (so that writer and reader cannot share a flip mistake).

#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTestUtilities.h"
#include "vtkUnsignedCharArray.h"
#include "vtkZooEXRReader.h"
#include "vtkZooEXRWriter.h"

#include "zooTestSupport.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{
float FromBits(std::uint32_t bits)
{
  float value;
  std::memcpy(&value, &bits, sizeof(value));
  return value;
}

vtkSmartPointer<vtkImageData> MakeImage(int w, int h, vtkDataArray* scalars)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(w, h, 1);
  image->GetPointData()->SetScalars(scalars);
  return image;
}

// Writes @p image to @p path and reads it back; nullptr when either step failed.
vtkSmartPointer<vtkImageData> RoundTrip(vtkImageData* image, const std::string& path)
{
  vtkNew<vtkZooEXRWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(path.c_str());
  if (!writer->Write())
  {
    return nullptr;
  }
  vtkNew<vtkZooEXRReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkSmartPointer<vtkImageData> result = reader->GetOutput();
  return reader->GetErrorCode() == 0 ? result : nullptr;
}

const float* FloatData(vtkImageData* image)
{
  auto* array = vtkFloatArray::SafeDownCast(image->GetPointData()->GetScalars());
  return array ? array->GetPointer(0) : nullptr;
}

void TestFloatRGBA(const std::string& dir, int w, int h, std::mt19937& random)
{
  const std::vector<float> specials = { std::numeric_limits<float>::quiet_NaN(),
    FromBits(0x7fc12345u), FromBits(0xffc00001u), std::numeric_limits<float>::infinity(),
    -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::denorm_min(),
    FromBits(0x00123456u), -FromBits(0x00000010u), -0.0f, 0.0f, -3.5f, 1.0e30f, 7.25f, 1.0f };
  std::uniform_real_distribution<float> values(-2.0f, 3.0f);
  std::uniform_int_distribution<std::size_t> pick(0, specials.size() * 3);
  vtkNew<vtkFloatArray> scalars;
  scalars->SetNumberOfComponents(4);
  scalars->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  float* data = scalars->GetPointer(0);
  for (vtkIdType i = 0; i < 4 * static_cast<vtkIdType>(w) * h; ++i)
  {
    const std::size_t k = pick(random);
    data[i] = k < specials.size() ? specials[k] : values(random);
  }
  // A marker at the bottom-left pixel (VTK's (0, 0)).
  data[0] = 42.0f;
  auto image = MakeImage(w, h, scalars);
  const std::string path = dir + "/TestZooEXRRoundTrip_" + std::to_string(w) + "x" +
    std::to_string(h) + ".exr";
  vtkSmartPointer<vtkImageData> back = RoundTrip(image, path);
  ZOO_CHECK(back != nullptr);
  if (!back)
  {
    return;
  }
  int dims[3];
  back->GetDimensions(dims);
  ZOO_CHECK(dims[0] == w && dims[1] == h && dims[2] == 1);
  int extent[6];
  back->GetExtent(extent);
  ZOO_CHECK(extent[0] == 0 && extent[1] == w - 1 && extent[2] == 0 && extent[3] == h - 1);
  vtkDataArray* read = back->GetPointData()->GetScalars();
  ZOO_CHECK(read && read->GetNumberOfComponents() == 4 && read->GetDataType() == VTK_FLOAT);
  ZOO_CHECK(read && read->GetName() && std::string(read->GetName()) == "RGBA");
  const float* readData = FloatData(back);
  ZOO_CHECK(readData != nullptr);
  if (readData && dims[0] == w && dims[1] == h)
  {
    ZOO_CHECK(std::memcmp(readData, data, sizeof(float) * 4 * w * h) == 0);
    ZOO_CHECK(readData[0] == 42.0f);
  }
}

void TestConversions(const std::string& dir)
{
  const int w = 3;
  const int h = 2;
  const vtkIdType n = w * h;

  // RGB float: A comes back as 1.
  vtkNew<vtkFloatArray> rgb;
  rgb->SetNumberOfComponents(3);
  rgb->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < 3 * n; ++i)
  {
    rgb->SetValue(i, 0.125f * static_cast<float>(i) - 1.0f);
  }
  auto back = RoundTrip(MakeImage(w, h, rgb), dir + "/TestZooEXRRoundTrip_rgb.exr");
  ZOO_CHECK(back != nullptr);
  if (back)
  {
    const float* d = FloatData(back);
    for (vtkIdType p = 0; p < n; ++p)
    {
      for (int c = 0; c < 3; ++c)
      {
        ZOO_CHECK(d[4 * p + c] == rgb->GetValue(3 * p + c));
      }
      ZOO_CHECK(d[4 * p + 3] == 1.0f);
    }
  }

  // Unsigned char RGBA: divided by 255.
  vtkNew<vtkUnsignedCharArray> bytes;
  bytes->SetNumberOfComponents(4);
  bytes->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < 4 * n; ++i)
  {
    bytes->SetValue(i, static_cast<unsigned char>((i * 37) % 256));
  }
  back = RoundTrip(MakeImage(w, h, bytes), dir + "/TestZooEXRRoundTrip_uchar.exr");
  ZOO_CHECK(back != nullptr);
  if (back)
  {
    const float* d = FloatData(back);
    for (vtkIdType i = 0; i < 4 * n; ++i)
    {
      ZOO_CHECK(d[i] == static_cast<float>(bytes->GetValue(i)) / 255.0f);
    }
  }

  // Grey + alpha double: rounded to float, grey spread over R, G, B.
  vtkNew<vtkDoubleArray> greyAlpha;
  greyAlpha->SetNumberOfComponents(2);
  greyAlpha->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < 2 * n; ++i)
  {
    greyAlpha->SetValue(i, 0.1 * static_cast<double>(i));
  }
  back = RoundTrip(MakeImage(w, h, greyAlpha), dir + "/TestZooEXRRoundTrip_greyalpha.exr");
  ZOO_CHECK(back != nullptr);
  if (back)
  {
    const float* d = FloatData(back);
    for (vtkIdType p = 0; p < n; ++p)
    {
      const float grey = static_cast<float>(greyAlpha->GetValue(2 * p));
      ZOO_CHECK(d[4 * p] == grey && d[4 * p + 1] == grey && d[4 * p + 2] == grey);
      ZOO_CHECK(d[4 * p + 3] == static_cast<float>(greyAlpha->GetValue(2 * p + 1)));
    }
  }

  // Grey float: A = 1.
  vtkNew<vtkFloatArray> grey;
  grey->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    grey->SetValue(i, -0.5f * static_cast<float>(i));
  }
  back = RoundTrip(MakeImage(w, h, grey), dir + "/TestZooEXRRoundTrip_grey.exr");
  ZOO_CHECK(back != nullptr);
  if (back)
  {
    const float* d = FloatData(back);
    for (vtkIdType p = 0; p < n; ++p)
    {
      ZOO_CHECK(d[4 * p] == grey->GetValue(p) && d[4 * p + 2] == grey->GetValue(p));
      ZOO_CHECK(d[4 * p + 3] == 1.0f);
    }
  }
}

// Little-endian helpers for the hand-built file.
void Put32(std::string& s, std::uint32_t v)
{
  for (int i = 0; i < 4; ++i)
  {
    s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
}

void PutAttribute(std::string& s, const char* name, const char* type, const std::string& value)
{
  s += name;
  s.push_back('\0');
  s += type;
  s.push_back('\0');
  Put32(s, static_cast<std::uint32_t>(value.size()));
  s += value;
}

std::string FloatBytes(float f)
{
  std::uint32_t bits;
  std::memcpy(&bits, &f, 4);
  std::string s;
  Put32(s, bits);
  return s;
}

// A 2x2 uncompressed EXR with HALF channels B and G and a FLOAT channel R (no A). File row 0
// (the top) holds R = 1, 2 and G = 0.5, 1; row 1 (the bottom) R = 3, 4 and G = 2, -2; B is 0.
void TestHandMadeFile(const std::string& dir)
{
  std::string chlist;
  for (const char* name : { "B", "G", "R" })
  {
    chlist += name;
    chlist.push_back('\0');
    Put32(chlist, name[0] == 'R' ? 2 : 1); // FLOAT, HALF
    Put32(chlist, 0);                      // pLinear and reserved
    Put32(chlist, 1);
    Put32(chlist, 1);
  }
  chlist.push_back('\0');
  std::string box;
  Put32(box, 0);
  Put32(box, 0);
  Put32(box, 1);
  Put32(box, 1);

  std::string file = "\x76\x2f\x31\x01";
  Put32(file, 2);
  PutAttribute(file, "channels", "chlist", chlist);
  PutAttribute(file, "compression", "compression", std::string(1, '\0'));
  PutAttribute(file, "dataWindow", "box2i", box);
  PutAttribute(file, "displayWindow", "box2i", box);
  PutAttribute(file, "lineOrder", "lineOrder", std::string(1, '\0'));
  PutAttribute(file, "pixelAspectRatio", "float", FloatBytes(1.0f));
  PutAttribute(file, "screenWindowCenter", "v2f", FloatBytes(0.0f) + FloatBytes(0.0f));
  PutAttribute(file, "screenWindowWidth", "float", FloatBytes(1.0f));
  file.push_back('\0');

  const std::uint16_t halves[2][2] = { { 0x3800, 0x3c00 }, { 0x4000, 0xc000 } };
  const float reds[2][2] = { { 1.0f, 2.0f }, { 3.0f, 4.0f } };
  std::vector<std::string> lines;
  for (int y = 0; y < 2; ++y)
  {
    std::string line;
    Put32(line, static_cast<std::uint32_t>(y));
    Put32(line, 2 * 2 + 2 * 2 + 2 * 4);
    line.append(4, '\0'); // B: two HALF zeros
    for (int x = 0; x < 2; ++x)
    {
      line.push_back(static_cast<char>(halves[y][x] & 0xff));
      line.push_back(static_cast<char>(halves[y][x] >> 8));
    }
    for (int x = 0; x < 2; ++x)
    {
      line += FloatBytes(reds[y][x]);
    }
    lines.push_back(line);
  }
  std::uint64_t offset = file.size() + 2 * 8;
  for (const std::string& line : lines)
  {
    Put32(file, static_cast<std::uint32_t>(offset));
    Put32(file, 0);
    offset += line.size();
  }
  for (const std::string& line : lines)
  {
    file += line;
  }
  const std::string path = dir + "/TestZooEXRRoundTrip_handmade.exr";
  {
    std::ofstream out(path, std::ios::binary);
    out << file;
  }

  vtkNew<vtkZooEXRReader> reader;
  reader->SetFileName(path.c_str());
  ZOO_CHECK(reader->CanReadFile(path.c_str()) == 3);
  // The extent is known from the header alone.
  reader->UpdateInformation();
  int whole[6] = { 0, 0, 0, 0, 0, 0 };
  reader->GetOutputInformation(0)->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
  ZOO_CHECK(whole[0] == 0 && whole[1] == 1 && whole[2] == 0 && whole[3] == 1 && whole[5] == 0);
  reader->Update();
  ZOO_CHECK(reader->GetErrorCode() == 0);
  const float* d = FloatData(reader->GetOutput());
  ZOO_CHECK(d != nullptr);
  if (!d)
  {
    return;
  }
  // VTK pixel (0, 0) is the bottom-left: file row 1, column 0.
  const float expected[4][4] = { { 3.0f, 2.0f, 0.0f, 1.0f }, { 4.0f, -2.0f, 0.0f, 1.0f },
    { 1.0f, 0.5f, 0.0f, 1.0f }, { 2.0f, 1.0f, 0.0f, 1.0f } };
  for (int p = 0; p < 4; ++p)
  {
    for (int c = 0; c < 4; ++c)
    {
      ZOO_CHECK(d[4 * p + c] == expected[p][c]);
    }
  }

  // And the writer puts VTK's bottom row last in the file: written-then-read keeps the marker.
  vtkNew<vtkZooEXRWriter> writer;
  writer->SetInputConnection(reader->GetOutputPort());
  const std::string copy = dir + "/TestZooEXRRoundTrip_handmade_copy.exr";
  writer->SetFileName(copy.c_str());
  ZOO_CHECK(writer->Write() == 1);
  vtkNew<vtkZooEXRReader> again;
  again->SetFileName(copy.c_str());
  again->Update();
  const float* e = FloatData(again->GetOutput());
  ZOO_CHECK(e != nullptr && std::memcmp(d, e, sizeof(expected)) == 0);
}
}

int TestZooEXRRoundTrip(int argc, char* argv[])
{
  char* temp =
    vtkTestUtilities::GetArgOrEnvOrDefault("-T", argc, argv, "VTK_TEMP_DIR", ".");
  const std::string dir = temp;
  delete[] temp;

  std::mt19937 random(20261214);
  const int sizes[][2] = { { 1, 1 }, { 2, 3 }, { 7, 5 }, { 64, 33 }, { 257, 3 }, { 1, 40 } };
  for (const auto& size : sizes)
  {
    TestFloatRGBA(dir, size[0], size[1], random);
  }
  TestConversions(dir);
  TestHandMadeFile(dir);

  if (zootest::Failures())
  {
    std::cerr << zootest::Failures() << " assertion(s) failed\n";
    return 1;
  }
  return 0;
}
