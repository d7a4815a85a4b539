// libFuzzer harness: any bytes as a transfer-function JSON string (vtkZooTransferFunction), and
// what a program does with one it accepted (Apply, GetBreakpoints). Errors are expected and
// silenced; a crash, a sanitizer report or a hang is a finding.
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkVolumeProperty.h"
#include "vtkZooTransferFunction.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  vtkObject::GlobalWarningDisplayOff();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string text(reinterpret_cast<const char*>(data), size);
  vtkNew<vtkZooTransferFunction> tf;
  if (tf->ReadJSONString(text.c_str()))
  {
    const double range[2] = { -3.0, 7.5 };
    vtkNew<vtkVolumeProperty> property;
    tf->Apply(property, range, true);
    std::vector<double> breakpoints;
    tf->GetBreakpoints(range, breakpoints);
  }
  return 0;
}
