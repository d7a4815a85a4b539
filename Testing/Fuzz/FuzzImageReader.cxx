// libFuzzer harness: any bytes as an image file, read the way zoo-compare reads one
// (vtkZooImageComparison::ReadImage: vtkZooEXRReader for OpenEXR, libpng through zooPNGDecode.h
// for PNG, chosen by the file's magic here so both readers see every input), then compared with
// itself. The readers take file names: each input is written to one file of this process.
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkSmartPointer.h"
#include "vtkZooImageComparison.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include <unistd.h>

namespace
{
std::string FileFor(const char* extension)
{
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir && *dir ? dir : "/tmp") + "/zoo-fuzz-image-" +
    std::to_string(static_cast<long>(getpid())) + extension;
}
}

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  vtkObject::GlobalWarningDisplayOff();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const bool png = size >= 4 && std::memcmp(data, "\x89PNG", 4) == 0;
  const std::string path = FileFor(png ? ".png" : ".exr");
  if (FILE* file = std::fopen(path.c_str(), "wb"))
  {
    const bool written = std::fwrite(data, 1, size, file) == size;
    if (std::fclose(file) != 0 || !written)
    {
      return 0;
    }
  }
  std::string why;
  vtkSmartPointer<vtkImageData> image = vtkZooImageComparison::ReadImage(path.c_str(), &why);
  if (image)
  {
    vtkNew<vtkZooImageComparison> comparison;
    comparison->SetTestData(image);
    comparison->SetReferenceData(image);
    comparison->Update();
  }
  std::remove(path.c_str());
  return 0;
}
