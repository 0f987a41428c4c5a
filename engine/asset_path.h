// Resolving asset references (package://, relative, absolute) inside an asset root folder.
#pragma once

#include <filesystem>
#include <string>

namespace gos {

// Resolves `reference` as written in `referring_file` (a URDF or mesh): "package://pkg/rest"
// maps to "<root>/rest" when root's folder name is pkg, else "<root>/pkg/rest" if that exists;
// a relative path is taken from referring_file's folder; an absolute path is kept. The result
// must lie inside `root`, else InputError("<referring_file>: path '<reference>' escapes the
// asset root <root>").
std::filesystem::path ResolveAssetPath(const std::string& reference,
                                       const std::filesystem::path& referring_file,
                                       const std::filesystem::path& root);

// True when `path` (after lexical normalisation, symlinks resolved where they exist) lies
// inside `root`.
bool IsInsideRoot(const std::filesystem::path& path, const std::filesystem::path& root);

}  // namespace gos
