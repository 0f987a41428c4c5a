#include "engine/asset_path.h"

#include <system_error>

#include "base/error.h"

namespace gos {
namespace fs = std::filesystem;

namespace {

fs::path Canonical(const fs::path& path) {
  std::error_code error;
  fs::path result = fs::weakly_canonical(fs::absolute(path), error);
  if (error) return fs::absolute(path).lexically_normal();
  return result.lexically_normal();
}

}  // namespace

bool IsInsideRoot(const fs::path& path, const fs::path& root) {
  const fs::path canonical_path = Canonical(path);
  const fs::path canonical_root = Canonical(root);
  auto root_it = canonical_root.begin();
  auto path_it = canonical_path.begin();
  for (; root_it != canonical_root.end(); ++root_it, ++path_it) {
    // A trailing separator yields an empty element: it matches anything below.
    if (root_it->empty()) return true;
    if (path_it == canonical_path.end() || *path_it != *root_it) return false;
  }
  return true;
}

fs::path ResolveAssetPath(const std::string& reference, const fs::path& referring_file,
                          const fs::path& root) {
  constexpr std::string_view kPackage = "package://";
  constexpr std::string_view kFile = "file://";
  fs::path resolved;
  if (reference.empty()) {
    throw InputError(referring_file.string() + ": empty asset path");
  }
  if (reference.rfind(kPackage, 0) == 0) {
    const std::string rest = reference.substr(kPackage.size());
    const size_t slash = rest.find('/');
    const std::string package = rest.substr(0, slash);
    const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
    const fs::path canonical_root = Canonical(root);
    if (canonical_root.filename() == package) {
      resolved = canonical_root / inside;
    } else if (std::error_code error; fs::exists(canonical_root / package, error)) {
      resolved = canonical_root / package / inside;
    } else {
      resolved = canonical_root / inside;
    }
  } else {
    fs::path path(reference.rfind(kFile, 0) == 0 ? reference.substr(kFile.size()) : reference);
    resolved = path.is_absolute() ? path : referring_file.parent_path() / path;
  }
  if (!IsInsideRoot(resolved, root)) {
    throw InputError(referring_file.string() + ": path '" + reference.substr(0, 200) +
                     (reference.size() > 200 ? "..." : "") + "' escapes the asset root " +
                     Canonical(root).string());
  }
  return Canonical(resolved);
}

}  // namespace gos
