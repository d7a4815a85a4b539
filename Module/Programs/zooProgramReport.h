// How the programs (zoo-render, zoo-reference) report: one line per failure ("<program>: error:
// ...", exit status 1), warnings on stderr and in the stats, VTK's own errors and warnings captured
// rather than printed, and crashes inside VTK turned into an error line as well. This is
// process-wide state by nature (VTK's output window is a singleton, a signal handler can only see
// globals), so it lives here; the program's name is set once, first thing in main().
#ifndef zooProgramReport_h
#define zooProgramReport_h

#include <string>
#include <vector>

namespace zoo
{
// The name every message starts with ("zoo" until set). Call once, first thing in main().
void SetProgramName(const std::string& name);

// Routes VTK's messages to the program (call once, before any VTK work) and silences vtkLogger.
void CaptureVTKMessages();

// Prints "<program>: error: <message>", discards the staged outputs (zooProgramOutputs.h) and
// exits with status 1 at once (no exit handlers: see there).
[[noreturn]] void Fail(const std::string& message);

// Prints "<program>: warning: <message>" and records it for the stats.
void Warn(const std::string& message);

// Records a warning for the stats without printing it (one that a failure line will follow).
void RecordWarning(const std::string& message);

// The warnings recorded so far, in order.
const std::vector<std::string>& Warnings();

// Turns any VTK error collected so far into a failure naming the stage.
void CheckVTKErrors(const std::string& stage);

// The last VTK error collected, or `fallback` if there is none, for an API that returned false.
std::string LastVTKError(const std::string& fallback);

// VTK warnings become the program's warnings (each distinct one once).
void FlushVTKWarnings();

// From now on a fatal signal prints "crashed (fatal signal) while <stage>" as the program's error,
// and an exception nothing caught "<what> while <stage>" (std::bad_alloc: "out of memory while
// <stage>"), exit status 1 (SetProgramName installs the latter, "while running").
void ReportCrashesAs(const std::string& stage);

// Fatal signals are the system's again, and uncaught exceptions are said to happen "while running".
void StopReportingCrashes();

// `text` as a JSON string, quotes included (", \ and control characters escaped), for the
// programs that write their JSON by hand.
std::string JsonQuoted(const std::string& text);

// The peak resident set size of the process so far, in MiB (0 if unknown), resets of the
// high-water mark (ResetRSSHighWater) included.
double PeakRSSMegabytes();

// The resident set size now, in MiB (-1 if unknown).
double CurrentRSSMegabytes();

// The resident set's high-water mark (Linux's VmHWM), in MiB (-1 if unknown): the same as
// PeakRSSMegabytes until ResetRSSHighWater lowers it; after a reset, the peak since.
double RSSHighWaterMegabytes();

// Resets the high-water mark to the resident set now (Linux >= 4.0, /proc/self/clear_refs), so
// that RSSHighWaterMegabytes then gives the peak of what follows; false where that failed.
bool ResetRSSHighWater();
}

#endif
