#include "zooProgramReport.h"

#include "zooProgramOutputs.h"

#include "vtkLogger.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <new>
#include <sstream>
#include <string>

namespace
{
// Collects VTK's errors and warnings instead of printing them, so that they become the program's
// own one-line messages.
class ZooOutputWindow : public vtkOutputWindow
{
public:
  static ZooOutputWindow* New();
  vtkTypeMacro(ZooOutputWindow, vtkOutputWindow);

  void DisplayText(const char* text) override
  {
    const std::string message = Condense(text ? text : "");
    switch (this->GetCurrentMessageType())
    {
      case MESSAGE_TYPE_ERROR:
        this->Errors.push_back(message);
        break;
      case MESSAGE_TYPE_WARNING:
      case MESSAGE_TYPE_GENERIC_WARNING:
        this->Warnings.push_back(message);
        break;
      default:
        break; // plain text and debug output are dropped
    }
  }

  // VTK's messages read "ERROR: In <file>, line <n>\n<class> (<address>): <text>\n\n": keep the
  // class and text, on one line.
  static std::string Condense(const std::string& text)
  {
    std::istringstream in(text);
    std::string line;
    std::string out;
    while (std::getline(in, line))
    {
      if (line.rfind("ERROR: In ", 0) == 0 || line.rfind("Warning: In ", 0) == 0 ||
        line.rfind("Generic Warning: In ", 0) == 0)
      {
        continue;
      }
      // Drop the object address "(0x...)".
      const auto open = line.find(" (0x");
      if (open != std::string::npos)
      {
        const auto close = line.find(')', open);
        if (close != std::string::npos)
        {
          line.erase(open, close - open + 1);
        }
      }
      while (!line.empty() && (line.back() == '\r' || line.back() == ' '))
      {
        line.pop_back();
      }
      if (!line.empty())
      {
        out += (out.empty() ? "" : " ") + line;
      }
    }
    return out;
  }

  std::vector<std::string> Errors;
  std::vector<std::string> Warnings;
};
vtkStandardNewMacro(ZooOutputWindow);

ZooOutputWindow* Output = nullptr; // owned by vtkOutputWindow's singleton
std::vector<std::string> RecordedWarnings;
std::string ProgramName = "zoo";

// A peer that crashes (VTK 9.1's partial pre-integration does on rays along degenerate faces)
// still ends with the program's one error line. The message is prepared before the risky stage, as
// only write() and _exit() may run inside a signal handler.
char CrashMessage[512] = "zoo: error: crashed\n";

std::atomic_flag CrashReported = ATOMIC_FLAG_INIT;

// What the program was doing (ReportCrashesAs), for an exception nothing caught.
char CrashStage[256] = "running";

extern "C" void ZooOnCrash(int signal)
{
  if (CrashReported.test_and_set())
  {
    for (;;) // another thread of the mapper is already reporting and exiting
    {
      pause();
    }
  }
  zoo::DiscardStagedOutputs();
  const size_t length = std::strlen(CrashMessage);
  if (write(STDERR_FILENO, CrashMessage, length) < 0)
  {
    // nothing more can be done
  }
  _exit(128 + signal);
}

// An exception nothing caught (VTK's readers let std::bad_alloc through when a file asks for
// more memory than there is): one error line and exit status 1, like every other error, instead
// of std::terminate's abort. Written from fixed buffers: after bad_alloc nothing may allocate.
void ZooOnTerminate()
{
  // Entered again (rethrow_exception can terminate when even its emergency memory is gone):
  // nothing more is said.
  static std::atomic_flag entered = ATOMIC_FLAG_INIT;
  if (entered.test_and_set())
  {
    _exit(1);
  }
  char message[768];
  const char* what = "std::terminate was called without an exception";
  try
  {
    if (std::exception_ptr thrown = std::current_exception())
    {
      what = "an exception nothing caught";
      std::rethrow_exception(thrown);
    }
  }
  catch (const std::bad_alloc&)
  {
    what = nullptr;
  }
  catch (const std::exception& e)
  {
    what = e.what();
  }
  catch (...)
  {
  }
  if (what)
  {
    std::snprintf(message, sizeof(message), "%s: error: %s while %s\n", ProgramName.c_str(),
      what, CrashStage);
  }
  else
  {
    std::snprintf(message, sizeof(message),
      "%s: error: out of memory while %s (more than this machine can give was asked for)\n",
      ProgramName.c_str(), CrashStage);
  }
  if (!CrashReported.test_and_set())
  {
    zoo::DiscardStagedOutputs();
    if (write(STDERR_FILENO, message, std::strlen(message)) < 0)
    {
      // nothing more can be done
    }
  }
  _exit(1);
}
}

namespace zoo
{
void SetProgramName(const std::string& name)
{
  ProgramName = name;
  std::snprintf(CrashMessage, sizeof(CrashMessage), "%s: error: crashed\n", name.c_str());
  std::set_terminate(ZooOnTerminate);
}

void CaptureVTKMessages()
{
  vtkNew<ZooOutputWindow> window;
  Output = window;
  vtkOutputWindow::SetInstance(window);
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
}

void Fail(const std::string& message)
{
  DiscardStagedOutputs();
  std::cout.flush();
  std::fflush(stdout);
  std::cerr << ProgramName << ": error: " << message << std::endl;
  // _exit, not exit: the exit handlers and static destructors are skipped, since after an error
  // with a render window alive one of them (Mesa's llvmpipe) could wait on a rasterizer thread
  // for ever (4 of about 250 failing runs hung so). Nothing needs them: every output is written
  // and flushed, or discarded, by now.
  _exit(1);
}

std::string JsonQuoted(const std::string& text)
{
  std::string out = "\"";
  for (const unsigned char ch : text)
  {
    if (ch == '"' || ch == '\\')
    {
      out += '\\';
      out += static_cast<char>(ch);
    }
    else if (ch < 0x20)
    {
      char code[8];
      std::snprintf(code, sizeof(code), "\\u%04x", ch);
      out += code;
    }
    else
    {
      out += static_cast<char>(ch);
    }
  }
  return out + "\"";
}

void Warn(const std::string& message)
{
  std::cerr << ProgramName << ": warning: " << message << std::endl;
  RecordedWarnings.push_back(message);
}

void RecordWarning(const std::string& message)
{
  RecordedWarnings.push_back(message);
}

const std::vector<std::string>& Warnings()
{
  return RecordedWarnings;
}

void CheckVTKErrors(const std::string& stage)
{
  if (Output && !Output->Errors.empty())
  {
    std::string message = stage + ": " + Output->Errors.front();
    if (Output->Errors.size() > 1)
    {
      message += " (and " + std::to_string(Output->Errors.size() - 1) + " more VTK errors)";
    }
    Fail(message);
  }
}

std::string LastVTKError(const std::string& fallback)
{
  return Output && !Output->Errors.empty() ? Output->Errors.back() : fallback;
}

void FlushVTKWarnings()
{
  if (!Output)
  {
    return;
  }
  for (const auto& w : Output->Warnings)
  {
    const std::string message = "VTK: " + w;
    if (std::find(RecordedWarnings.begin(), RecordedWarnings.end(), message) ==
      RecordedWarnings.end())
    {
      Warn(message);
    }
  }
  Output->Warnings.clear();
}

void ReportCrashesAs(const std::string& stage)
{
  std::snprintf(CrashMessage, sizeof(CrashMessage),
    "%s: error: crashed (fatal signal) while %s (a fault inside VTK)\n", ProgramName.c_str(),
    stage.c_str());
  std::snprintf(CrashStage, sizeof(CrashStage), "%s", stage.c_str());
  std::set_terminate(ZooOnTerminate);
  for (int signal : { SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT })
  {
    std::signal(signal, ZooOnCrash);
  }
}

void StopReportingCrashes()
{
  std::snprintf(CrashStage, sizeof(CrashStage), "running");
  for (int signal : { SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT })
  {
    std::signal(signal, SIG_DFL);
  }
}

namespace
{
// The process's peak as it stood at the last ResetRSSHighWater: the reset lowers the kernel's
// high-water mark, and with it what getrusage reports, so the peak so far is kept here.
double PeakAtLastReset = 0.0;
}

double PeakRSSMegabytes()
{
  double peak = std::max(PeakAtLastReset, RSSHighWaterMegabytes());
  struct rusage usage;
  if (getrusage(RUSAGE_SELF, &usage) == 0)
  {
    peak = std::max(peak, static_cast<double>(usage.ru_maxrss) / 1024.0); // KiB on Linux
  }
  return peak;
}

double CurrentRSSMegabytes()
{
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  if (!(statm >> size >> resident))
  {
    return -1.0;
  }
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

double RSSHighWaterMegabytes()
{
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
  {
    if (line.rfind("VmHWM:", 0) == 0)
    {
      return std::atof(line.c_str() + 6) / 1024.0; // kB
    }
  }
  return -1.0;
}

bool ResetRSSHighWater()
{
  PeakAtLastReset = PeakRSSMegabytes();
  {
    std::ofstream clear("/proc/self/clear_refs");
    if (!clear || !(clear << "5" << std::flush))
    {
      return false;
    }
  }
  const double highWater = RSSHighWaterMegabytes();
  return highWater >= 0.0 && highWater <= CurrentRSSMegabytes() + 1.0;
}
}
