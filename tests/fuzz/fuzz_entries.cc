#include "tests/fuzz/fuzz_entries.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include <tinyxml.h>

#include "base/error.h"
#include "engine/image_io.h"
#include "engine/mesh.h"
#include "engine/robot_model.h"
#include "engine/xml_limits.h"
#include "policy/checkpoint.h"
#include "policy/evaluation.h"
#include "policy/flops.h"
#include "policy/network.h"
#include "policy/trace.h"
#include "scenes/dataset.h"

namespace gos::fuzz {

namespace {

namespace fs = std::filesystem;

// A folder of this process for the targets that read files (removed at exit).
const fs::path& ScratchDir() {
  static const fs::path dir = [] {
    const fs::path path = fs::temp_directory_path() / ("gos_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(path);
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(ScratchDir(), ignored);
    });
    return path;
  }();
  return dir;
}

void WriteFile(const fs::path& path, const char* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
}

[[noreturn]] void OracleFailed(const char* target, const std::string& what) {
  std::fprintf(stderr, "gos fuzz %s: oracle failed: %s\n", target, what.c_str());
  std::abort();
}

// Runs `parse`; an InputError is the expected refusal.
template <typename Parse>
void Refusable(const Parse& parse) {
  try {
    parse();
  } catch (const InputError&) {
  }
}

// The deepest element nesting of TinyXML's own tree for `text`, walked iteratively.
int TinyXmlDepth(const std::string& text) {
  TiXmlDocument document;
  document.Parse(text.c_str());
  int deepest = 0;
  std::vector<std::pair<const TiXmlNode*, int>> stack{{&document, 0}};
  while (!stack.empty()) {
    const auto [node, depth] = stack.back();
    stack.pop_back();
    for (const TiXmlNode* child = node->FirstChild(); child != nullptr;
         child = child->NextSibling()) {
      if (child->Type() != TiXmlNode::TINYXML_ELEMENT) continue;
      deepest = std::max(deepest, depth + 1);
      stack.push_back({child, depth + 1});
    }
  }
  return deepest;
}

std::string Text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace

int FuzzUrdf(const uint8_t* data, size_t size) {
  const std::string text = Text(data, size);
  bool checked = true;
  try {
    CheckXmlText(text, "fuzz.urdf");
  } catch (const InputError&) {
    checked = false;
  }
  if (checked) {
    const int ours = XmlElementDepth(text), tinyxml = TinyXmlDepth(text);
    if (tinyxml > ours) {
      OracleFailed("urdf", "TinyXML nests " + std::to_string(tinyxml) +
                               " deep, XmlElementDepth says " + std::to_string(ours));
    }
  }
  Refusable([&] { ParseUrdfString(text, "fuzz.urdf", ScratchDir(), ScratchDir()); });
  return 0;
}

int FuzzMesh(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* const kExtensions[] = {".obj", ".stl", ".dae"};
  const fs::path file = ScratchDir() / (std::string("mesh") + kExtensions[data[0] % 3]);
  WriteFile(file, reinterpret_cast<const char*>(data + 1), size - 1);
  Refusable([&] {
    for (const MeshPiece& piece : LoadMeshFile(file, ScratchDir())) {
      const TriangleMesh& mesh = *piece.mesh;
      for (const uint32_t index : mesh.indices) {
        if (index >= mesh.positions.size()) OracleFailed("mesh", "index out of range");
      }
      for (const Eigen::Vector3f& p : mesh.positions) {
        if (!p.allFinite()) OracleFailed("mesh", "a vertex is not finite");
      }
    }
  });
  return 0;
}

int FuzzPng(const uint8_t* data, size_t size) {
  Refusable([&] {
    const PngImage image = DecodePngBytes(std::vector<uint8_t>(data, data + size), "fuzz.png");
    if (image.samples.size() != image.num_samples()) {
      OracleFailed("png", "sample count does not match the size");
    }
  });
  return 0;
}

int FuzzDatasetMeta(const uint8_t* data, size_t size) {
  Refusable([&] { ParseDemoEpisodeJson(Text(data, size), "meta.json"); });
  return 0;
}

int FuzzDatasetObservation(const uint8_t* data, size_t size) {
  const std::string text = Text(data, size);
  const size_t split = text.find('\0');
  const fs::path dir = ScratchDir() / "obs";
  fs::create_directories(dir);
  const std::string cameras = text.substr(0, split);
  const std::string segments = split == std::string::npos ? "{}" : text.substr(split + 1);
  WriteFile(dir / "cameras.json", cameras.data(), cameras.size());
  WriteFile(dir / "segments.json", segments.data(), segments.size());
  Refusable([&] { ReadObservation(dir); });
  return 0;
}

int FuzzTrace(const uint8_t* data, size_t size) {
  const std::string text = Text(data, size);
  Refusable([&] { ParseTraceJson(text, "trace.json"); });
  Refusable([&] { ParseEpisodeTraceJson(text, "trace.json"); });
  return 0;
}

int FuzzCheckpointMeta(const uint8_t* data, size_t size) {
  Refusable([&] {
    const CheckpointMetadata meta = ParseCheckpointMetadataJson(Text(data, size), "fuzz.ckpt");
    // Build what LoadCheckpoint builds next, while it is cheap.
    const double gflops =
        CountFlops(meta.variant, meta.config, meta.config.num_views, meta.config.max_segments)
            .total_gflops;
    if (gflops > 0.05) return;
    std::string joined;
    for (size_t i = 2; i < meta.vocabulary.size(); ++i) joined += meta.vocabulary[i] + " ";
    const Policy policy(meta.variant, meta.config, TextTokenizer(std::vector<std::string>{joined}),
                        /*seed=*/0);
    (void)policy.schedule();
  });
  return 0;
}

int FuzzEvalResults(const uint8_t* data, size_t size) {
  Refusable([&] { ParseEvalResultsJson(Text(data, size), "results.json"); });
  return 0;
}

const std::vector<FuzzTarget>& FuzzTargets() {
  static const std::vector<FuzzTarget> targets = {
      {"urdf", FuzzUrdf},
      {"mesh", FuzzMesh},
      {"png", FuzzPng},
      {"dataset_meta", FuzzDatasetMeta},
      {"dataset_observation", FuzzDatasetObservation},
      {"trace", FuzzTrace},
      {"checkpoint_meta", FuzzCheckpointMeta},
      {"eval_results", FuzzEvalResults},
  };
  return targets;
}

}  // namespace gos::fuzz
