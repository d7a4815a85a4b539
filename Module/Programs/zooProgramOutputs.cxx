#include "zooProgramOutputs.h"

#include "zooAtomicFile.h"
#include "zooProgramReport.h"

#include <climits>
#include <cstdio>
#include <cstring>
#include <vector>

#include <unistd.h>

namespace zoo
{
namespace
{
std::vector<AtomicFile> Staged;
std::vector<std::string> Requested; // the names the program gave, beside Staged

// The temporary paths again, in fixed storage the crash reporter can read without allocating.
constexpr int MaxOutputs = 16;
char TempPaths[MaxOutputs][PATH_MAX];
volatile int TempCount = 0;

const AtomicFile* Lookup(const std::string& target)
{
  for (std::size_t i = 0; i < Staged.size(); ++i)
  {
    if (Requested[i] == target)
    {
      return &Staged[i];
    }
  }
  return nullptr;
}

const AtomicFile& Find(const std::string& target)
{
  const AtomicFile* file = Lookup(target);
  if (!file)
  {
    Fail("internal: the output " + target + " was not staged");
  }
  return *file;
}
}

std::string StageOutput(const std::string& target)
{
  AtomicFile file;
  std::string why;
  if (!PrepareAtomicFile(target, file, why))
  {
    Fail("cannot write " + target + ": " + why);
  }
  for (const AtomicFile& other : Staged)
  {
    if (other.Target == file.Target)
    {
      Fail("two outputs name the same file " + target);
    }
  }
  if (TempCount >= MaxOutputs || file.Temp.size() >= PATH_MAX)
  {
    Fail("cannot write " + target + ": too many outputs or too long a path");
  }
  std::strcpy(TempPaths[TempCount], file.Temp.c_str());
  TempCount = TempCount + 1;
  Staged.push_back(file);
  Requested.push_back(target);
  return file.Temp;
}

void WriteStagedBytes(const std::string& target, const void* data, std::size_t size)
{
  const AtomicFile& file = Find(target);
  std::string why;
  if (!WriteWholeFile(file.Temp, data, size, why))
  {
    Fail("cannot write " + target + ": " + why);
  }
}

void WriteStagedText(const std::string& target, const std::string& text)
{
  WriteStagedBytes(target, text.data(), text.size());
}

void CommitOutputs()
{
  for (std::size_t i = 0; i < Staged.size(); ++i)
  {
    std::string why;
    if (!CommitAtomicFile(Staged[i], why))
    {
      Fail("cannot write " + Staged[i].Target + ": " + why);
    }
    TempPaths[i][0] = '\0'; // renamed: nothing left to discard
  }
  Staged.clear();
  Requested.clear();
  TempCount = 0;
}

void DiscardStagedOutputs()
{
  for (int i = 0; i < TempCount; ++i)
  {
    if (TempPaths[i][0])
    {
      ::unlink(TempPaths[i]);
    }
  }
}
}
