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
#include "studio/studio_script.h"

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

namespace {

// tests/fuzz/trace/episode_small.json: one step, views front (5 segments, 3 blocks, a heatmap)
// and wrist (3 segments), a pruned segment in each.
constexpr const char* kStudioFuzzTrace = R"json(
{"schema":2,"steps":[{"model":"gos","config":"small","schedule":"B3,C2,A",
"segment_source":"parts","task":"open_oven","variant":"canonical","language":"open the oven door",
"seed":12345678901234,"step":3,"views":[{"camera":"front","width":96,"height":64,
"segments":[{"id":0,"name":"table/top","area_px":2000,"bbox_px":[0,30,96,64]},{"id":1,
"name":"oven/door","area_px":400,"bbox_px":[10,10,40,30]},{"id":2,"name":"oven/handle",
"area_px":30,"bbox_px":[15,12,35,14]},{"id":3,"name":"","area_px":25,"bbox_px":[50,5,55,10]},
{"id":4,"name":"panda/hand","area_px":12,"bbox_px":[60,0,64,3]}],"blocks":[{"kind":"merge",
"tokens":[{"members":[0,3],"goal_attention":0.5},{"members":[1,4],
"goal_attention":0.3333333333333333},{"members":[2],"goal_attention":0.125}],"groups":[{"token":0,
"inputs":[0,3],"weights":[0.25,0.75]},{"token":1,"inputs":[1,4],"weights":[0.6,0.4]}],
"pruned":[]},{"kind":"prune","tokens":[{"members":[0,3],"goal_attention":0.7},{"members":[2],
"goal_attention":0.25}],"groups":[],"pruned":[{"input":1,"members":[1,4],"score":0.05}]},
{"kind":"plain","tokens":[{"members":[0,3],"goal_attention":0.6},{"members":[2],
"goal_attention":0.4}],"groups":[],"pruned":[]}],"heatmap_size":4,"heatmap":[0.0,0.0,0.0,0.0,0.0,
0.5,0.25,0.0,0.0,0.125,0.125,0.0,0.0,0.0,0.0,0.0],"argmax_px":[30.0,22.5],"labels":[],
"rgb_png_base64":"","depth_png_base64":""},{"camera":"wrist","width":96,"height":64,
"segments":[{"id":0,"name":"oven/handle","area_px":900,"bbox_px":[0,0,60,30]},{"id":1,
"name":"oven/door","area_px":800,"bbox_px":[0,30,96,64]},{"id":2,"name":"","area_px":10,
"bbox_px":[90,0,95,2]}],"blocks":[{"kind":"merge","tokens":[{"members":[0],"goal_attention":0.4},
{"members":[1],"goal_attention":0.3},{"members":[2],"goal_attention":0.1}],"groups":[],
"pruned":[]},{"kind":"prune","tokens":[{"members":[0],"goal_attention":0.5},{"members":[1],
"goal_attention":0.4}],"groups":[],"pruned":[{"input":2,"members":[2],"score":0.1}]},
{"kind":"plain","tokens":[{"members":[0],"goal_attention":0.55},{"members":[1],
"goal_attention":0.45}],"groups":[],"pruned":[]}],"heatmap_size":0,"heatmap":[],"argmax_px":[0.0,
0.0],"labels":[],"rgb_png_base64":"","depth_png_base64":""}],"action":{"target_W":[0.31,-0.125,
0.9876543210123],"euler_xyz_deg":[180.0,2.5,92.5],"quaternion_xyzw":[0.7071067811865476,
0.7071067811865476,0.0,0.0],"gripper_open":false,"ignore_collisions":true}}],"outcome":null})json";

}  // namespace

int FuzzStudioScript(const uint8_t* data, size_t size) {
  static const std::shared_ptr<const EpisodeTrace> trace =
      std::make_shared<const EpisodeTrace>(ParseEpisodeTraceJson(kStudioFuzzTrace, "a.json"));
  const StudioTraceLoader load = [](const fs::path& path) {
    if (path == "a.json" || path == "b.json") return trace;
    throw InputError(path.string() + ": no such trace");
  };
  Refusable([&] {
    StudioScript script = ParseStudioScript(Text(data, size), "fuzz.script");
    StudioSelection selection;
    CheckStudioScript(selection, load, &script);
    for (const StudioCommand& command : script.commands) {
      ApplyStudioCommand(command, &selection);
      if (!selection.trace) continue;
      const int steps = static_cast<int>(selection.trace->steps.size());
      if (selection.step < 0 || selection.step >= steps) OracleFailed("studio_script", "step");
      const int views = static_cast<int>(selection.trace->steps[selection.step].views.size());
      if (selection.view < 0 || selection.view >= views) OracleFailed("studio_script", "view");
      if (selection.block < 0 || selection.block > NumBlocks(selection)) {
        OracleFailed("studio_script", "block");
      }
    }
  });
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
      {"studio_script", FuzzStudioScript},
  };
  return targets;
}

}  // namespace gos::fuzz
