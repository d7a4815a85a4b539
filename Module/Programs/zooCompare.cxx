// zoo-compare: compares a test image with a reference image (.exr or .png) through
// vtkZooImageComparison, prints the metrics and optionally writes them as JSON and the absolute
// difference as EXR. Exit status: 0 success, 1 error (message on stderr), 2 a bound exceeded.

#include "vtkCommand.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkZooEXRWriter.h"
#include "vtkZooImageComparison.h"

#include "zooProgramOutputs.h"
#include "zooProgramReport.h"

#include <vtk_jsoncpp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

using zoo::Fail;

namespace
{
const char* const Usage =
  "usage: zoo-compare TEST REFERENCE [--threshold T] [--json FILE] [--diff FILE.exr]\n"
  "                   [--max-rmse X] [--max-abs X] [--ignore-nan]\n"
  "\n"
  "Compares TEST with REFERENCE (.exr or .png; premultiplied RGBA; PNG samples divided by\n"
  "255, or by 65535 when 16-bit; an EXR needs channels R, G, B, A missing reads as 1)\n"
  "and prints rmse, max_abs, psnr (dB, peak 1, inf when identical), pixels_off (pixels with a\n"
  "channel differing by more than T, default 1/255), pixels, nan_pixels (left out of the other\n"
  "metrics) and max_at (x y from the bottom-left of the largest error).\n"
  "  --json FILE      also write the metrics as a JSON object (non-finite numbers as \"inf\")\n"
  "  --diff FILE.exr  write the per-channel absolute difference as float EXR\n"
  "  --max-rmse X     exit 2 when rmse > X\n"
  "  --max-abs X      exit 2 when max_abs > X\n"
  "  --ignore-nan     let NaN pixels pass the bounds (by default a bound fails when any\n"
  "                   pixel is NaN in either image: a NaN is never within a bound)\n"
  "Outputs are written only when the comparison succeeds (a bound exceeded included), each\n"
  "complete or not at all.\n"
  "Exit status: 0 success, 1 error, 2 a bound exceeded.\n";

bool ParseNumber(const char* text, double& value)
{
  char* end = nullptr;
  value = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(value) && value >= 0.0;
}

// Keeps VTK's error messages for one line on stderr instead of VTK's multi-line print.
class ErrorCatcher : public vtkCommand
{
public:
  static ErrorCatcher* New() { return new ErrorCatcher; }
  void Execute(vtkObject*, unsigned long, void* callData) override
  {
    if (this->Message.empty() && callData)
    {
      std::string text = static_cast<const char*>(callData);
      const std::size_t colon = text.find("): ");
      text = colon == std::string::npos ? text : text.substr(colon + 3);
      while (!text.empty() && (text.back() == '\n' || text.back() == ' '))
      {
        text.pop_back();
      }
      this->Message = text;
    }
  }
  std::string Message;
};

std::string Number(double value)
{
  if (std::isnan(value))
  {
    return "nan";
  }
  if (std::isinf(value))
  {
    return value > 0 ? "inf" : "-inf";
  }
  std::ostringstream text;
  text.precision(9);
  text << value;
  return text.str();
}

Json::Value JsonNumber(double value)
{
  // JSON has no infinities: non-finite values become the strings "inf", "-inf", "nan".
  return std::isfinite(value) ? Json::Value(value) : Json::Value(Number(value));
}
}

int main(int argc, char* argv[])
{
  zoo::SetProgramName("zoo-compare");
  std::vector<std::string> files;
  bool ignoreNaN = false;
  double threshold = 1.0 / 255.0;
  double maxRMSE = -1.0;
  double maxAbs = -1.0;
  std::string jsonFile;
  std::string diffFile;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h")
    {
      std::cout << Usage;
      return 0;
    }
    if (arg == "--ignore-nan")
    {
      ignoreNaN = true;
      continue;
    }
    const bool takesValue = arg == "--threshold" || arg == "--json" || arg == "--diff" ||
      arg == "--max-rmse" || arg == "--max-abs";
    if (takesValue)
    {
      if (i + 1 >= argc)
      {
        Fail(arg + " needs a value (see --help)");
      }
      const char* value = argv[++i];
      double number = 0.0;
      if (arg == "--json")
      {
        jsonFile = value;
      }
      else if (arg == "--diff")
      {
        diffFile = value;
      }
      else if (!ParseNumber(value, number))
      {
        Fail(arg + " needs a non-negative number, got '" + value + "'");
      }
      else if (arg == "--threshold")
      {
        threshold = number;
      }
      else if (arg == "--max-rmse")
      {
        maxRMSE = number;
      }
      else
      {
        maxAbs = number;
      }
    }
    else if (arg.size() > 1 && arg[0] == '-')
    {
      Fail("unknown option " + arg + " (see --help)");
    }
    else
    {
      files.push_back(arg);
    }
  }
  if (files.size() != 2)
  {
    Fail("expected TEST and REFERENCE image files, got " + std::to_string(files.size()) +
      " file arguments (see --help)");
  }

  for (const std::string* output : { &jsonFile, &diffFile })
  {
    if (!output->empty())
    {
      zoo::StageOutput(*output); // checked now, written at the end (zooProgramOutputs.h)
    }
  }

  std::string why;
  vtkSmartPointer<vtkImageData> test = vtkZooImageComparison::ReadImage(files[0].c_str(), &why);
  if (!test)
  {
    Fail(why);
  }
  vtkSmartPointer<vtkImageData> reference =
    vtkZooImageComparison::ReadImage(files[1].c_str(), &why);
  if (!reference)
  {
    Fail(why);
  }

  vtkNew<vtkZooImageComparison> comparison;
  vtkNew<ErrorCatcher> catcher;
  comparison->AddObserver(vtkCommand::ErrorEvent, catcher);
  comparison->SetThreshold(threshold);
  comparison->SetTestData(test);
  comparison->SetReferenceData(reference);
  comparison->Update();
  if (!comparison->GetValid())
  {
    Fail(catcher->Message.empty() ? "the images cannot be compared" : catcher->Message);
  }

  int maxAt[2];
  comparison->GetMaxErrorPixel(maxAt);
  std::cout << "rmse: " << Number(comparison->GetRMSE()) << "\n"
            << "max_abs: " << Number(comparison->GetMaxAbsError()) << "\n"
            << "psnr: " << Number(comparison->GetPSNR()) << "\n"
            << "pixels_off: " << comparison->GetPixelsOff() << "\n"
            << "pixels: " << comparison->GetNumberOfPixels() << "\n"
            << "nan_pixels: " << comparison->GetNaNPixels() << "\n"
            << "max_at: " << maxAt[0] << " " << maxAt[1] << "\n";

  std::vector<std::string> exceeded;
  if (maxRMSE >= 0.0 && !(comparison->GetRMSE() <= maxRMSE))
  {
    exceeded.push_back("rmse " + Number(comparison->GetRMSE()) + " exceeds --max-rmse " +
      Number(maxRMSE));
  }
  if (maxAbs >= 0.0 && !(comparison->GetMaxAbsError() <= maxAbs))
  {
    exceeded.push_back("max_abs " + Number(comparison->GetMaxAbsError()) +
      " exceeds --max-abs " + Number(maxAbs));
  }
  // The metrics leave NaN pixels out; a bound must not pass over them unless asked to.
  if ((maxRMSE >= 0.0 || maxAbs >= 0.0) && comparison->GetNaNPixels() > 0 && !ignoreNaN)
  {
    exceeded.push_back(std::to_string(comparison->GetNaNPixels()) +
      " pixels are NaN in one image or both, so they are not within the bounds "
      "(--ignore-nan lets them pass)");
  }

  if (!jsonFile.empty())
  {
    Json::Value root(Json::objectValue);
    root["test"] = files[0];
    root["reference"] = files[1];
    root["threshold"] = threshold;
    root["rmse"] = JsonNumber(comparison->GetRMSE());
    root["max_abs"] = JsonNumber(comparison->GetMaxAbsError());
    root["psnr"] = JsonNumber(comparison->GetPSNR());
    root["pixels_off"] = static_cast<Json::Int64>(comparison->GetPixelsOff());
    root["pixels"] = static_cast<Json::Int64>(comparison->GetNumberOfPixels());
    root["nan_pixels"] = static_cast<Json::Int64>(comparison->GetNaNPixels());
    root["max_at"] = Json::Value(Json::arrayValue);
    root["max_at"].append(maxAt[0]);
    root["max_at"].append(maxAt[1]);
    root["within_bounds"] = exceeded.empty();
    root["ignore_nan"] = ignoreNaN;
    Json::StreamWriterBuilder builder;
    builder["indentation"] = "  ";
    zoo::WriteStagedText(jsonFile, Json::writeString(builder, root) + "\n");
  }

  if (!diffFile.empty())
  {
    vtkNew<vtkZooEXRWriter> writer;
    vtkNew<ErrorCatcher> writeCatcher;
    writer->AddObserver(vtkCommand::ErrorEvent, writeCatcher);
    writer->SetInputConnection(comparison->GetOutputPort());
    writer->WriteToMemoryOn();
    if (!writer->Write() || !writer->GetResult())
    {
      Fail(writeCatcher->Message.empty() ? "cannot write " + diffFile : writeCatcher->Message);
    }
    zoo::WriteStagedBytes(diffFile, writer->GetResult()->GetPointer(0),
      static_cast<std::size_t>(writer->GetResult()->GetNumberOfValues()));
  }
  zoo::CommitOutputs();

  for (const std::string& line : exceeded)
  {
    std::cerr << "zoo-compare: " << line << "\n";
  }
  return exceeded.empty() ? 0 : 2;
}
