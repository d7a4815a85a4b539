// The error paths of vtkZooEXRReader and vtkZooEXRWriter: each must report one error through
// vtkErrorMacro (caught here by an observer, so nothing is printed), set the error code, leave an
// empty output and never leave a partial file behind.

#include "vtkCommand.h"
#include "vtkErrorCode.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkTestUtilities.h"
#include "vtkUnsignedCharArray.h"
#include "vtkZooEXRReader.h"
#include "vtkZooEXRWriter.h"

#include "zooTestSupport.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include <dirent.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

namespace
{
using ErrorObserver = zootest::MessageCounter;

bool Exists(const std::string& path)
{
  return static_cast<bool>(std::ifstream(path));
}

// Temporary files of an atomic write left in `dir` (".<name>.tmp-<pid>-<n>").
int LeftoverTemps(const std::string& dir)
{
  int count = 0;
  if (DIR* d = opendir(dir.c_str()))
  {
    while (dirent* entry = readdir(d))
    {
      const std::string name = entry->d_name;
      count += name[0] == '.' && name.find(".tmp-") != std::string::npos ? 1 : 0;
    }
    closedir(d);
  }
  return count;
}

vtkIdType NumberOfPoints(vtkZooEXRReader* reader)
{
  return reader->GetOutput() ? reader->GetOutput()->GetNumberOfPoints() : 0;
}

std::string ReadAll(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

vtkNew<vtkImageData> MakeFloatImage(int w, int h)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(w, h, 1);
  image->AllocateScalars(VTK_FLOAT, 4);
  auto* data = vtkFloatArray::SafeDownCast(image->GetPointData()->GetScalars())->GetPointer(0);
  unsigned int state = 12345u;
  for (vtkIdType i = 0; i < 4 * static_cast<vtkIdType>(w) * h; ++i)
  {
    // Noise does not compress, so truncation cuts into the pixel data.
    state = state * 1664525u + 1013904223u;
    data[i] = static_cast<float>(state >> 8) / 65536.0f;
  }
  return image;
}

// A 4x4 EXR holding the channels `names` (each of `type`), written with OpenEXR directly: the
// files vtkZooEXRWriter never makes.
void WriteChannels(const std::string& path, const std::vector<std::string>& names,
  Imf::PixelType type)
{
  Imf::Header header(4, 4);
  Imf::FrameBuffer frameBuffer;
  std::vector<unsigned int> values(16 * names.size(), 1u);
  for (std::size_t c = 0; c < names.size(); ++c)
  {
    header.channels().insert(names[c], Imf::Channel(type));
    frameBuffer.insert(names[c],
      Imf::Slice(type, reinterpret_cast<char*>(values.data() + 16 * c), sizeof(unsigned int),
        4 * sizeof(unsigned int)));
  }
  Imf::OutputFile file(path.c_str(), header);
  file.setFrameBuffer(frameBuffer);
  file.writePixels(4);
}

void TestReader(const std::string& dir)
{
  vtkNew<ErrorObserver> errors;
  vtkNew<vtkZooEXRReader> reader;
  reader->AddObserver(vtkCommand::ErrorEvent, errors);
  ZOO_CHECK(std::string(reader->GetFileExtensions()) == ".exr");
  ZOO_CHECK(reader->GetDescriptiveName() != nullptr);

  // No file name.
  reader->Update();
  ZOO_CHECK(errors->Errors == 1);
  ZOO_CHECK(reader->GetErrorCode() == vtkErrorCode::NoFileNameError);

  // Missing file.
  errors->Reset();
  const std::string missing = dir + "/TestZooEXRErrors_missing.exr";
  std::remove(missing.c_str());
  reader->SetFileName(missing.c_str());
  ZOO_CHECK(reader->CanReadFile(missing.c_str()) == 0);
  reader->Update();
  ZOO_CHECK(errors->Errors == 1);
  ZOO_CHECK(errors->Last.find("TestZooEXRErrors_missing.exr") != std::string::npos);
  ZOO_CHECK(reader->GetErrorCode() == vtkErrorCode::FileNotFoundError);
  ZOO_CHECK(NumberOfPoints(reader) == 0);

  // A text file, and an empty one.
  errors->Reset();
  const std::string text = dir + "/TestZooEXRErrors_text.exr";
  {
    std::ofstream out(text);
    out << "this is not an image\n";
  }
  ZOO_CHECK(reader->CanReadFile(text.c_str()) == 0);
  reader->SetFileName(text.c_str());
  reader->Update();
  ZOO_CHECK(errors->Errors == 1);
  ZOO_CHECK(reader->GetErrorCode() == vtkErrorCode::UnrecognizedFileTypeError);
  ZOO_CHECK(NumberOfPoints(reader) == 0);
  const std::string empty = dir + "/TestZooEXRErrors_empty.exr";
  {
    std::ofstream out(empty);
  }
  ZOO_CHECK(reader->CanReadFile(empty.c_str()) == 0);

  // Missing colour channels and integer channels are refused; a missing alpha reads as opaque.
  struct ChannelCase
  {
    std::vector<std::string> Names;
    Imf::PixelType Type;
    const char* Expected; // empty: must read
  };
  const ChannelCase channelCases[] = {
    { { "R", "G", "A" }, Imf::FLOAT, "channel B missing (the file has: A G R)" },
    { { "Y" }, Imf::HALF, "channel R, G, B missing (the file has: Y)" },
    { { "R", "G", "B", "A" }, Imf::UINT, "channel R, G, B, A holds unsigned integers" },
    { { "R", "G", "B" }, Imf::HALF, "" },
  };
  int channelCase = 0;
  for (const ChannelCase& c : channelCases)
  {
    const std::string path =
      dir + "/TestZooEXRErrors_channels" + std::to_string(channelCase++) + ".exr";
    WriteChannels(path, c.Names, c.Type);
    errors->Reset();
    reader->SetFileName(path.c_str());
    reader->Update();
    if (*c.Expected)
    {
      ZOO_CHECK(errors->Errors == 1 && errors->Last.find(c.Expected) != std::string::npos,
        "refused with '" + std::string(c.Expected) + "', got '" + errors->Last + "'");
      ZOO_CHECK(reader->GetErrorCode() == vtkErrorCode::FileFormatError);
      ZOO_CHECK(NumberOfPoints(reader) == 0);
    }
    else
    {
      ZOO_CHECK(errors->Errors == 0 && NumberOfPoints(reader) == 16, "RGB half reads");
      vtkDataArray* rgba = reader->GetOutput()->GetPointData()->GetScalars();
      ZOO_CHECK(rgba && rgba->GetComponent(5, 3) == 1.0, "a missing alpha reads as 1");
    }
  }

  // A good file reads, then truncated copies of it fail.
  const std::string good = dir + "/TestZooEXRErrors_good.exr";
  vtkNew<vtkZooEXRWriter> writer;
  writer->SetInputData(MakeFloatImage(64, 64));
  writer->SetFileName(good.c_str());
  ZOO_CHECK(writer->Write() == 1);
  ZOO_CHECK(reader->CanReadFile(good.c_str()) == 3);
  errors->Reset();
  reader->SetFileName(good.c_str());
  reader->Update();
  ZOO_CHECK(errors->Errors == 0);
  ZOO_CHECK(reader->GetErrorCode() == vtkErrorCode::NoError);
  ZOO_CHECK(NumberOfPoints(reader) == 64 * 64);

  const std::string bytes = ReadAll(good);
  ZOO_CHECK(bytes.size() > 1000);
  const std::size_t cuts[] = { 10, 200, bytes.size() / 2, bytes.size() - 16 };
  for (std::size_t cut : cuts)
  {
    const std::string truncated =
      dir + "/TestZooEXRErrors_truncated" + std::to_string(cut) + ".exr";
    {
      std::ofstream out(truncated, std::ios::binary);
      out.write(bytes.data(), static_cast<std::streamsize>(cut));
    }
    errors->Reset();
    reader->SetFileName(truncated.c_str());
    reader->Update();
    ZOO_CHECK(errors->Errors == 1);
    ZOO_CHECK(reader->GetErrorCode() != vtkErrorCode::NoError);
    ZOO_CHECK(NumberOfPoints(reader) == 0);
    if (errors->Errors != 1)
    {
      std::cerr << "  (" << errors->Errors << " errors: " << errors->Last << "; file cut at "
                << cut << " of " << bytes.size() << " bytes)\n";
    }
  }
}

void TestWriter(const std::string& parent)
{
  // A folder of its own: other tests write beside it at the same time, and the checks count the
  // temporary files left in it.
  const std::string dir = parent + "/TestZooEXRErrors.d";
  mkdir(dir.c_str(), 0777);
  vtkNew<ErrorObserver> errors;
  vtkNew<vtkZooEXRWriter> writer;
  writer->AddObserver(vtkCommand::ErrorEvent, errors);

  // No file name.
  writer->SetInputData(MakeFloatImage(4, 4));
  ZOO_CHECK(writer->Write() == 0);
  ZOO_CHECK(errors->Errors == 1);
  ZOO_CHECK(writer->GetErrorCode() == vtkErrorCode::NoFileNameError);

  // No input.
  errors->Reset();
  vtkNew<vtkZooEXRWriter> lonely;
  lonely->AddObserver(vtkCommand::ErrorEvent, errors);
  const std::string noInput = dir + "/TestZooEXRErrors_noinput.exr";
  std::remove(noInput.c_str());
  lonely->SetFileName(noInput.c_str());
  ZOO_CHECK(lonely->Write() == 0);
  ZOO_CHECK(errors->Errors == 1);
  ZOO_CHECK(lonely->GetErrorCode() != vtkErrorCode::NoError);
  ZOO_CHECK(!Exists(noInput));

  // A folder that does not exist.
  errors->Reset();
  const std::string unwritable = dir + "/TestZooEXRErrors_no_such_folder/out.exr";
  writer->SetFileName(unwritable.c_str());
  ZOO_CHECK(writer->Write() == 0);
  ZOO_CHECK(errors->Errors == 1);
  ZOO_CHECK(writer->GetErrorCode() == vtkErrorCode::CannotOpenFileError);
  ZOO_CHECK(!Exists(unwritable) && LeftoverTemps(dir + "/TestZooEXRErrors_no_such_folder") == 0);

  // A good write, then failing writes to the same name must leave the good file untouched.
  errors->Reset();
  const std::string path = dir + "/TestZooEXRErrors_keep.exr";
  writer->SetFileName(path.c_str());
  ZOO_CHECK(writer->Write() == 1);
  ZOO_CHECK(errors->Errors == 0);
  ZOO_CHECK(writer->GetErrorCode() == vtkErrorCode::NoError);
  const std::string before = ReadAll(path);

  vtkNew<vtkImageData> ints;
  ints->SetDimensions(3, 3, 1);
  ints->AllocateScalars(VTK_INT, 1);
  writer->SetInputData(ints);
  ZOO_CHECK(writer->Write() == 0);
  ZOO_CHECK(errors->Errors == 1);
  ZOO_CHECK(errors->Last.find("unsupported scalar type") != std::string::npos);
  ZOO_CHECK(writer->GetErrorCode() == vtkErrorCode::FileFormatError);

  errors->Reset();
  vtkNew<vtkImageData> nothing;
  writer->SetInputData(nothing);
  ZOO_CHECK(writer->Write() == 0);
  ZOO_CHECK(errors->Errors == 1);
  ZOO_CHECK(writer->GetErrorCode() != vtkErrorCode::NoError);

  errors->Reset();
  vtkNew<vtkImageData> fiveComponents;
  fiveComponents->SetDimensions(2, 2, 1);
  fiveComponents->AllocateScalars(VTK_FLOAT, 5);
  writer->SetInputData(fiveComponents);
  ZOO_CHECK(writer->Write() == 0);
  ZOO_CHECK(errors->Errors == 1);

  ZOO_CHECK(ReadAll(path) == before);
  ZOO_CHECK(LeftoverTemps(dir) == 0);

  // A write that fails halfway (a file-size limit, as a full disk would): an error, the old file
  // unchanged, no temporary file left. SIGXFSZ is ignored so that write() returns EFBIG.
  {
    const int tempsBefore = LeftoverTemps(dir);
    errors->Reset();
    writer->SetInputData(MakeFloatImage(256, 256));
    struct rlimit old;
    getrlimit(RLIMIT_FSIZE, &old);
    struct rlimit small = old;
    small.rlim_cur = 4096;
    auto* previous = std::signal(SIGXFSZ, SIG_IGN);
    setrlimit(RLIMIT_FSIZE, &small);
    const int written = writer->Write();
    setrlimit(RLIMIT_FSIZE, &old);
    std::signal(SIGXFSZ, previous);
    ZOO_CHECK(written == 0);
    ZOO_CHECK(errors->Errors == 1);
    ZOO_CHECK(writer->GetErrorCode() != vtkErrorCode::NoError);
    ZOO_CHECK(ReadAll(path) == before);
    ZOO_CHECK(LeftoverTemps(dir) == tempsBefore);
  }

  // A symbolic link: its target is replaced, the link stays a link.
  {
    const std::string target = dir + "/TestZooEXRErrors_link_target.exr";
    const std::string link = dir + "/TestZooEXRErrors_link.exr";
    std::remove(link.c_str());
    { std::ofstream(target) << "old"; }
    ZOO_CHECK(symlink("TestZooEXRErrors_link_target.exr", link.c_str()) == 0);
    errors->Reset();
    writer->SetInputData(MakeFloatImage(8, 8));
    writer->SetFileName(link.c_str());
    ZOO_CHECK(writer->Write() == 1);
    ZOO_CHECK(errors->Errors == 0);
    struct stat info;
    ZOO_CHECK(lstat(link.c_str(), &info) == 0 && S_ISLNK(info.st_mode));
    ZOO_CHECK(ReadAll(target).size() > 100);
  }

  // A target that is not a regular file is refused, and left as it is.
  for (const std::string& special : { std::string("/dev/null"), dir })
  {
    errors->Reset();
    writer->SetFileName(special.c_str());
    ZOO_CHECK(writer->Write() == 0);
    ZOO_CHECK(errors->Errors == 1);
    ZOO_CHECK(errors->Last.find("not a regular file") != std::string::npos);
    ZOO_CHECK(writer->GetErrorCode() == vtkErrorCode::CannotOpenFileError);
  }
  struct stat devNull;
  ZOO_CHECK(stat("/dev/null", &devNull) == 0 && S_ISCHR(devNull.st_mode));
  writer->SetFileName(path.c_str());

  // WriteToMemory: no file name needed, the same bytes as the file, no file touched.
  {
    errors->Reset();
    vtkNew<vtkZooEXRWriter> memory;
    memory->AddObserver(vtkCommand::ErrorEvent, errors);
    memory->SetInputData(MakeFloatImage(16, 8));
    memory->WriteToMemoryOn();
    ZOO_CHECK(memory->Write() == 1);
    ZOO_CHECK(errors->Errors == 0);
    vtkUnsignedCharArray* bytes = memory->GetResult();
    ZOO_CHECK(bytes && bytes->GetNumberOfValues() > 100);
    const std::string file = dir + "/TestZooEXRErrors_memory.exr";
    memory->WriteToMemoryOff();
    memory->SetFileName(file.c_str());
    ZOO_CHECK(memory->Write() == 1);
    const std::string written = ReadAll(file);
    ZOO_CHECK(bytes && written.size() == static_cast<std::size_t>(bytes->GetNumberOfValues()) &&
      std::equal(written.begin(), written.end(), bytes->GetPointer(0),
        [](char a, unsigned char b) { return static_cast<unsigned char>(a) == b; }));
  }

  // The writer recovers: the next good write succeeds and clears the error code.
  errors->Reset();
  writer->SetInputData(MakeFloatImage(2, 2));
  ZOO_CHECK(writer->Write() == 1);
  ZOO_CHECK(errors->Errors == 0);
  ZOO_CHECK(writer->GetErrorCode() == vtkErrorCode::NoError);
}
}

int TestZooEXRErrors(int argc, char* argv[])
{
  char* temp =
    vtkTestUtilities::GetArgOrEnvOrDefault("-T", argc, argv, "VTK_TEMP_DIR", ".");
  const std::string dir = temp;
  delete[] temp;

  TestReader(dir);
  TestWriter(dir);

  if (zootest::Failures())
  {
    std::cerr << zootest::Failures() << " assertion(s) failed\n";
    return 1;
  }
  return 0;
}
