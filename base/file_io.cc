#include "base/file_io.h"

#include <unistd.h>

#include <fstream>

#include "base/error.h"

namespace gos {

namespace fs = std::filesystem;

void WriteFileAtomically(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on a chain of string '+'.
  std::string name = ".";
  name.append(path.filename().string()).append(".tmp-").append(std::to_string(::getpid()));
  const fs::path temporary = path.parent_path() / name;
  try {
    write(temporary);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
  std::error_code error;
  fs::rename(temporary, path, error);
  if (error) {
    fs::remove(temporary, error);
    throw InputError(path.string() + ": cannot write (" + error.message() + ")");
  }
}

void WriteBytesAtomically(const fs::path& path, const void* data, size_t size) {
  WriteFileAtomically(path, [&](const fs::path& temporary) {
    std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
    if (!stream) throw InputError(path.string() + ": cannot open for writing");
    stream.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
    stream.close();
    if (!stream) throw InputError(path.string() + ": write failed");
  });
}

void WriteTextFileAtomically(const fs::path& path, const std::string& text) {
  WriteBytesAtomically(path, text.data(), text.size());
}

void CreateOutputDirectory(const fs::path& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir)) {
    throw InputError(dir.string() + ": cannot create output folder" +
                     (error ? " (" + error.message() + ")" : ""));
  }
  // A folder that exists but cannot be written to fails here rather than half-way.
  if (::access(dir.c_str(), W_OK) != 0) {
    throw InputError(dir.string() + ": output folder is not writable");
  }
}

}  // namespace gos
