// How zoo-render reports: one line per failure ("zoo-render: error: ...", exit status 1), warnings
// on stderr and in the stats, VTK's own errors and warnings captured rather than printed, and
// crashes inside a peer turned into an error line as well. This is process-wide state by nature
// (VTK's output window is a singleton, a signal handler can only see globals), so it lives here.
#ifndef zooRenderReport_h
#define zooRenderReport_h

#include <string>
#include <vector>

namespace ZooRender
{
// Routes VTK's messages to zoo-render (call once, before any VTK work) and silences vtkLogger.
void CaptureVTKMessages();

// Prints "zoo-render: error: <message>" and exits with status 1.
[[noreturn]] void Fail(const std::string& message);

// Prints "zoo-render: warning: <message>" and records it for the stats.
void Warn(const std::string& message);

// Records a warning for the stats without printing it (one that a failure line will follow).
void RecordWarning(const std::string& message);

// The warnings recorded so far, in order.
const std::vector<std::string>& Warnings();

// Turns any VTK error collected so far into a failure naming the stage.
void CheckVTKErrors(const std::string& stage);

// The last VTK error collected, or `fallback` if there is none, for an API that returned false.
std::string LastVTKError(const std::string& fallback);

// VTK warnings become zoo-render warnings (each distinct one once).
void FlushVTKWarnings();

// From now on a fatal signal prints "crashed (fatal signal) while <stage>" as zoo-render's error.
void ReportCrashesAs(const std::string& stage);
}

#endif
