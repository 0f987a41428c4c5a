#include "cli/output_paths.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <exception>
#include <string>
#include <system_error>

#include "base/error.h"
#include "base/file_io.h"

namespace gos {

void CheckWritableOutputFile(const std::filesystem::path& out, const char* flag) {
  const std::string name = flag;
  if (out.empty()) throw InputError(name + ": no file given");
  std::error_code error;
  if (std::filesystem::is_directory(out, error)) {
    throw InputError(name + " " + out.string() + ": is a folder, not a file");
  }
  const std::filesystem::path parent =
      out.parent_path().empty() ? std::filesystem::path(".") : out.parent_path();
  if (!std::filesystem::is_directory(parent, error)) {
    throw InputError(name + " " + out.string() + ": folder " + parent.string() + " does not exist");
  }
  if (::access(parent.c_str(), W_OK) != 0) {
    throw InputError(name + " " + out.string() + ": folder " + parent.string() +
                     " is not writable");
  }
  // access() says yes to root for any folder (/proc included): create a file there to be sure.
  const std::filesystem::path probe = parent / (".gos-write-probe-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    const int code = errno;
    if (code != EEXIST) {
      throw InputError(name + " " + out.string() + ": cannot create a file in " + parent.string() +
                       " (" + std::strerror(code) + ")");
    }
  } else {
    ::close(fd);
    ::unlink(probe.c_str());
  }
}

void PrepareOutputFolder(const std::filesystem::path& out, const std::filesystem::path& subfolder) {
  if (out.empty()) throw InputError("--out: no folder given");
  std::error_code error;
  if (std::filesystem::exists(out, error) && !std::filesystem::is_directory(out, error)) {
    throw InputError("--out " + out.string() + ": exists and is not a folder");
  }
  const std::filesystem::path inner = subfolder.empty() ? out : out / subfolder;
  try {
    CreateOutputDirectory(inner);
  } catch (const std::exception& e) {
    throw InputError("--out " + out.string() + ": cannot create " + inner.string() + " (" +
                     e.what() + ")");
  }
  if (::access(out.c_str(), W_OK) != 0 || ::access(inner.c_str(), W_OK) != 0) {
    throw InputError("--out " + out.string() + ": folder is not writable");
  }
}

}  // namespace gos
