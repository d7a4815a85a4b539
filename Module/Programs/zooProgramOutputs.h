// The outputs of one program run (images, stats, JSON), replaced all together or not at all.
// Each output is staged first, before the work: its target is checked (a symlink is followed; a
// target that is not a regular file or lies in a missing folder fails the run at once, before
// minutes of rendering) and a temporary name beside it is chosen (zooAtomicFile.h). Images are
// encoded in memory (vtkPNGWriter's and vtkZooEXRWriter's WriteToMemory) and every output is
// written here under its temporary name, each write, the fsync and the close checked;
// CommitOutputs then renames them all over their targets. Fail() and the crash reporter remove
// the temporary files, so a run that fails -- a bad input, a blank image, a full disk, a crash --
// leaves every earlier output as it was. Process-wide by nature, like zooProgramReport (a signal
// handler can only see globals).
#ifndef zooProgramOutputs_h
#define zooProgramOutputs_h

#include <string>

namespace zoo
{
// Checks `target` and returns the temporary path to write it under; Fail()s when the target
// cannot be replaced. Staging the same target twice is an error (two options naming one file).
std::string StageOutput(const std::string& target);

// Writes `text` to the staged output `target` (every write, the fsync and the close checked);
// Fail()s naming `target` on any failure.
void WriteStagedText(const std::string& target, const std::string& text);

// Writes `size` bytes to the staged output `target`, as WriteStagedText.
void WriteStagedBytes(const std::string& target, const void* data, std::size_t size);

// Renames every staged output over its target, in the order staged; Fail()s at the first that
// cannot be renamed (those renamed before it stay: a rename within one folder fails only when the
// folder changed under the run).
void CommitOutputs();

// Removes the temporary file of every staged output not yet committed. Async-signal-safe (the
// crash reporter calls it); Fail() calls it too.
void DiscardStagedOutputs();
}

#endif
