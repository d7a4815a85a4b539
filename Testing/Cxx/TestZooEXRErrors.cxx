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
#include "vtkZooEXRReader.h"
#include "vtkZooEXRWriter.h"

#include "zooTestSupport.h"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>

namespace
{
using ErrorObserver = zootest::MessageCounter;

bool Exists(const std::string& path)
{
  return static_cast<bool>(std::ifstream(path));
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

void TestWriter(const std::string& dir)
{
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
  ZOO_CHECK(!Exists(unwritable) && !Exists(unwritable + ".partial"));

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
  ZOO_CHECK(!Exists(path + ".partial"));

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
