/**
 * @file zooAtomicFile.h
 * @brief Replacing a file all at once: written beside it under a temporary name, renamed over it.
 *
 * A reader of the target sees either the old file or the complete new one, never a partial one,
 * and a failed write (a full disk, a file-size limit, an I/O error at close) leaves the old file
 * as it was. The rules, shared by vtkZooEXRWriter and the programs' outputs:
 *  - a symbolic link is followed: its target is replaced and the link stays a link;
 *  - a target that exists and is not a regular file (a device, a folder, a fifo) is refused, so
 *    that /dev/sda or a folder is never replaced by a rename;
 *  - the temporary file lies in the target's folder (a rename within one file system is atomic),
 *    its name starts with '.' and holds the process id;
 *  - every write, the fsync and the close are checked; the new file keeps the old one's mode.
 *
 * Private header of ZooVolume::Filters (not installed).
 */
#ifndef zooAtomicFile_h
#define zooAtomicFile_h

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace zoo
{
// A target made ready for an atomic replacement by PrepareAtomicFile.
struct AtomicFile
{
  std::string Target; // the file that will be replaced (a symlink resolved)
  std::string Temp;   // where to write first, beside Target
  bool TargetExists = false;
  mode_t Mode = 0;    // Target's permission bits when it exists
};

inline std::string SystemError(int error)
{
  return std::strerror(error);
}

// Resolves `path` and chooses the temporary name; false with `why` when the target cannot be
// replaced (a non-regular file, a dangling link, a folder that is missing).
inline bool PrepareAtomicFile(const std::string& path, AtomicFile& file, std::string& why)
{
  if (path.empty())
  {
    why = "no file name given";
    return false;
  }
  file = AtomicFile();
  file.Target = path;
  struct stat link;
  if (::lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode))
  {
    char resolved[PATH_MAX];
    if (!::realpath(path.c_str(), resolved))
    {
      why = path + " is a symbolic link to a file that cannot be reached (" +
        SystemError(errno) + ")";
      return false;
    }
    file.Target = resolved;
  }
  struct stat target;
  if (::stat(file.Target.c_str(), &target) == 0)
  {
    if (!S_ISREG(target.st_mode))
    {
      why = path + " exists and is not a regular file (" +
        (S_ISDIR(target.st_mode) ? std::string("a folder") : std::string("a device, fifo or socket")) +
        "): refused";
      return false;
    }
    file.TargetExists = true;
    file.Mode = target.st_mode & 07777;
  }
  const std::size_t slash = file.Target.rfind('/');
  const std::string folder = slash == std::string::npos ? "." : file.Target.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? file.Target : file.Target.substr(slash + 1);
  struct stat dir;
  if (::stat(folder.c_str(), &dir) != 0 || !S_ISDIR(dir.st_mode))
  {
    why = "the folder of " + path + " does not exist";
    return false;
  }
  // One process may prepare several outputs: a counter keeps their temporary names apart.
  static std::atomic<unsigned> counter{ 0 };
  file.Temp = (slash == std::string::npos ? std::string() : folder) + "." + name + ".tmp-" +
    std::to_string(static_cast<long>(::getpid())) + "-" + std::to_string(counter++);
  return true;
}

// Writes `size` bytes to `path` (created, or truncated), checking every write, the fsync and the
// close; false with `why` on any failure (the file may then be partial: remove it).
inline bool WriteWholeFile(const std::string& path, const void* data, std::size_t size,
  std::string& why)
{
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0)
  {
    why = "cannot create " + path + " (" + SystemError(errno) + ")";
    return false;
  }
  const char* bytes = static_cast<const char*>(data);
  std::size_t done = 0;
  while (done < size)
  {
    const ssize_t n = ::write(fd, bytes + done, size - done);
    if (n < 0 && errno == EINTR)
    {
      continue;
    }
    if (n <= 0)
    {
      why = "write failed (" + SystemError(n < 0 ? errno : ENOSPC) + ")";
      ::close(fd);
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0)
  {
    why = "fsync failed (" + SystemError(errno) + ")";
    ::close(fd);
    return false;
  }
  if (::close(fd) != 0)
  {
    why = "close failed (" + SystemError(errno) + ")";
    return false;
  }
  return true;
}

// Gives the complete temporary file the old file's mode and renames it over the target; false
// with `why` (the temporary file is then removed).
inline bool CommitAtomicFile(const AtomicFile& file, std::string& why)
{
  if (file.TargetExists && ::chmod(file.Temp.c_str(), file.Mode) != 0)
  {
    why = "cannot set the mode of " + file.Temp + " (" + SystemError(errno) + ")";
    ::unlink(file.Temp.c_str());
    return false;
  }
  if (std::rename(file.Temp.c_str(), file.Target.c_str()) != 0)
  {
    why = "cannot rename " + file.Temp + " over " + file.Target + " (" + SystemError(errno) + ")";
    ::unlink(file.Temp.c_str());
    return false;
  }
  return true;
}
}

#endif
