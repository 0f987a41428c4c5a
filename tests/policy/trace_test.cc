#include "policy/trace.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "engine/image_io.h"
#include "tests/support/files.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

using Json = nlohmann::ordered_json;

// A small consistent trace, schedule "B3,C2,A".
//   front: 5 segments. B3 merges {0, 3} and {1, 4}, keeps {2}; C2 prunes {1, 4}; A keeps
//          {0, 3} and {2}. A 4x4 heatmap of exact binary fractions.
//   wrist: 3 segments. B3 has nothing to merge; C2 prunes {2}; A keeps {0} and {1}. No heatmap.
Trace MakeTrace() {
  Trace trace;
  trace.model = "gos";
  trace.config = "small";
  trace.schedule = "B3,C2,A";
  trace.segment_source = "parts";
  trace.task = "open_oven";
  trace.variant = "canonical";
  trace.language = "open the oven door";
  trace.seed = 12345678901234ull;
  trace.step = 3;

  TraceView front;
  front.camera = "front";
  front.width = 96;
  front.height = 64;
  front.segments = {{0, "table/top", 2000, {0, 30, 96, 64}},
                    {1, "oven/door", 400, {10, 10, 40, 30}},
                    {2, "oven/handle", 30, {15, 12, 35, 14}},
                    {3, "", 25, {50, 5, 55, 10}},
                    {4, "panda/hand", 12, {60, 0, 64, 3}}};
  TraceBlock merge{BlockKind::kMerge,
                   {{{0, 3}, 0.5}, {{1, 4}, 1.0 / 3}, {{2}, 0.125}},
                   {{0, {0, 3}, {0.25, 0.75}}, {1, {1, 4}, {0.6, 0.4}}},
                   {}};
  TraceBlock prune{BlockKind::kPrune, {{{0, 3}, 0.7}, {{2}, 0.25}}, {}, {{1, {1, 4}, 0.05}}};
  TraceBlock plain{BlockKind::kPlain, {{{0, 3}, 0.6}, {{2}, 0.4}}, {}, {}};
  front.blocks = {merge, prune, plain};
  front.heatmap_size = 4;
  front.heatmap.assign(16, 0.0);
  front.heatmap[5] = 0.5;
  front.heatmap[6] = 0.25;
  front.heatmap[9] = 0.125;
  front.heatmap[10] = 0.125;
  front.argmax_px = {30.0, 22.5};

  TraceView wrist;
  wrist.camera = "wrist";
  wrist.width = 96;
  wrist.height = 64;
  wrist.segments = {{0, "oven/handle", 900, {0, 0, 60, 30}},
                    {1, "oven/door", 800, {0, 30, 96, 64}},
                    {2, "", 10, {90, 0, 95, 2}}};
  wrist.blocks = {
      {BlockKind::kMerge, {{{0}, 0.4}, {{1}, 0.3}, {{2}, 0.1}}, {}, {}},
      {BlockKind::kPrune, {{{0}, 0.5}, {{1}, 0.4}}, {}, {{2, {2}, 0.1}}},
      {BlockKind::kPlain, {{{0}, 0.55}, {{1}, 0.45}}, {}, {}},
  };

  // The wrist's label map: each segment's pixels a block inside its bbox, within its area.
  wrist.labels.assign(96 * 64, -1);
  const auto label_rect = [&](int label, int x0, int y0, int x1, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) wrist.labels[y * 96 + x] = label;
  };
  label_rect(0, 0, 0, 30, 30);   // 900 px
  label_rect(1, 0, 30, 25, 62);  // 800 px
  label_rect(2, 90, 0, 95, 2);   // 10 px
  PngImage rgb{96, 64, 3, 8, {}};
  PngImage depth{96, 64, 1, 16, {}};
  for (int i = 0; i < 96 * 64; ++i) {
    rgb.samples.insert(rgb.samples.end(),
                       {static_cast<uint16_t>(i % 96), static_cast<uint16_t>(i / 96), 200});
    depth.samples.push_back(static_cast<uint16_t>(500 + i % 700));
  }
  wrist.rgb_png = EncodePngBytes(rgb, "test rgb");
  wrist.depth_png = EncodePngBytes(depth, "test depth");

  trace.views = {front, wrist};
  trace.action.target_W = Eigen::Vector3d(0.31, -0.125, 0.9876543210123);
  trace.action.euler_xyz_deg = Eigen::Vector3d(180, 2.5, 92.5);
  trace.action.quaternion_xyzw = Eigen::Vector4d(0.7071067811865476, 0.7071067811865476, 0, 0);
  trace.action.gripper_open = false;
  trace.action.ignore_collisions = true;
  return trace;
}

// The JSON of MakeTrace() changed by `edit`, parsed as "trace.json": expects exactly `message`.
void ExpectRefused(const std::function<void(Json&)>& edit, const std::string& message) {
  Json json = Json::parse(TraceToJson(MakeTrace()));
  edit(json);
  try {
    ParseTraceJson(json.dump(), "trace.json");
    ADD_FAILURE() << "accepted; expected: " << message;
  } catch (const InputError& error) {
    EXPECT_EQ(error.what(), message);
  }
}

TEST(TraceTest, TheTestTraceIsValid) { EXPECT_NO_THROW(ValidateTrace(MakeTrace(), "test")); }

TEST(TraceTest, RoundTripsThroughJsonAndFiles) {
  const Trace trace = MakeTrace();
  EXPECT_EQ(ParseTraceJson(TraceToJson(trace), "trace.json"), trace);
  testing::TempDir dir;
  const auto path = dir.path() / "trace.json";
  Trace second = trace;
  second.step = 4;
  const EpisodeTrace episode{{trace, second}, TraceOutcome{true, "door opened", 5}};
  WriteTrace(path, episode);
  const EpisodeTrace read_episode = ReadTrace(path);
  EXPECT_EQ(read_episode, episode);
  const Trace& read = read_episode.steps[0];
  EXPECT_EQ(read, trace);
  // The label map and the images come back exactly.
  EXPECT_EQ(read.views[1].labels, trace.views[1].labels);
  EXPECT_EQ(DecodePngBytes(read.views[1].rgb_png, "rgb").samples,
            DecodePngBytes(trace.views[1].rgb_png, "rgb").samples);
  // Doubles other than the heatmap read back bit-identical (1/3, 0.9876543210123).
  EXPECT_EQ(read.views[0].blocks[0].tokens[1].goal_attention, 1.0 / 3);
  EXPECT_EQ(read.action.target_W.z(), 0.9876543210123);
  EXPECT_EQ(read.seed, 12345678901234ull);
}

TEST(TraceTest, HeatmapValuesAreRoundedToSixSignificantDigits) {
  Trace trace = MakeTrace();
  // 16 values (i + 1) / 136, summing to 1, none exact in 6 digits.
  for (int i = 0; i < 16; ++i) trace.views[0].heatmap[i] = (i + 1) / 136.0;
  const std::string json = TraceToJson(trace);
  EXPECT_NE(json.find("0.00735294,"), std::string::npos) << "1/136 is written as 0.00735294";
  const Trace read = ParseTraceJson(json, "trace.json");
  for (int i = 0; i < 16; ++i) {
    const double written = trace.views[0].heatmap[i];
    EXPECT_EQ(read.views[0].heatmap[i], RoundHeatmapValue(written));
    EXPECT_LE(std::abs(read.views[0].heatmap[i] - written), 5e-6 * written);
  }
  // Once rounded, a trace is a fixed point: the same bytes again, and equal.
  EXPECT_EQ(TraceToJson(read), json);
  Trace rounded = trace;
  for (double& value : rounded.views[0].heatmap) value = RoundHeatmapValue(value);
  EXPECT_EQ(read, rounded);
}

TEST(TraceTest, SameTraceGivesTheSameBytesInAFixedKeyOrder) {
  const std::string json = TraceToJson(MakeTrace());
  EXPECT_EQ(TraceToJson(MakeTrace()), json);
  testing::TempDir dir;
  WriteTrace(dir.path() / "a.json", EpisodeTrace{{MakeTrace()}, std::nullopt});
  WriteTrace(dir.path() / "b.json", EpisodeTrace{{MakeTrace()}, std::nullopt});
  const std::string file =
      R"({"schema":4,"steps":[)" + json.substr(0, json.size() - 1) + R"(],"outcome":null})" + "\n";
  EXPECT_EQ(testing::ReadFile(dir.path() / "a.json"), file);
  EXPECT_EQ(testing::ReadFile(dir.path() / "b.json"), file);
  // One line; keys in the order of the structs, every key present.
  EXPECT_EQ(json.find('\n'), json.size() - 1);
  EXPECT_EQ(json.rfind(R"({"model":"gos","config":"small","schedule":"B3,C2,A",)"
                       R"("segment_source":"parts","task":"open_oven","variant":"canonical",)"
                       R"("language":"open the oven door","seed":12345678901234,"step":3,)"
                       R"("views":[{"camera":"front","width":96,"height":64,"segments":[)"
                       R"({"id":0,"name":"table/top","area_px":2000,"bbox_px":[0,30,96,64]},)",
                       0),
            0u)
      << json.substr(0, 400);
  EXPECT_NE(json.find(R"({"kind":"plain","tokens":[{"members":[0,3],"goal_attention":0.6},)"
                      R"({"members":[2],"goal_attention":0.4}],"groups":[],"pruned":[]})"),
            std::string::npos);
  EXPECT_NE(json.find(R"("pruned":[{"input":1,"members":[1,4],"score":0.05}])"), std::string::npos);
  EXPECT_NE(json.find(R"("action":{"target_W":[0.31,-0.125,0.9876543210123],)"
                      R"("euler_xyz_deg":[180.0,2.5,92.5],)"),
            std::string::npos);
}

// MakeTrace() as a one-step episode file changed by `edit`: expects exactly `message`.
void ExpectEpisodeRefused(const std::function<void(Json&)>& edit, const std::string& message) {
  Json json = Json::parse(EpisodeTraceToJson(EpisodeTrace{{MakeTrace()}, std::nullopt}));
  edit(json);
  try {
    ParseEpisodeTraceJson(json.dump(), "trace.json");
    ADD_FAILURE() << "accepted; expected: " << message;
  } catch (const InputError& error) {
    EXPECT_EQ(error.what(), message);
  }
}

TEST(TraceTest, RefusesOtherSchemaVersions) {
  ExpectEpisodeRefused([](Json& json) { json["schema"] = 1; },
                       "trace.json: trace schema 1 is not supported (expected 4)");
  // The version is checked before anything else: a future trace with new fields still
  // fails on its schema.
  ExpectEpisodeRefused(
      [](Json& json) {
        json["schema"] = 5;
        json["new_field"] = true;
        json.erase("steps");
      },
      "trace.json: trace schema 5 is not supported (expected 4)");
  ExpectEpisodeRefused([](Json& json) { json.erase("schema"); },
                       "trace.json: missing field 'schema'");
  ExpectEpisodeRefused([](Json& json) { json["schema"] = "2"; },
                       "trace.json: schema: expected an integer, got string");
  // A schema-1 file (one step at the top level) fails on its version.
  Json old = Json::parse(TraceToJson(MakeTrace()));
  old["schema"] = 1;
  try {
    ParseEpisodeTraceJson(old.dump(), "old.json");
    ADD_FAILURE() << "accepted a schema-1 trace";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(), "old.json: trace schema 1 is not supported (expected 4)");
  }
}

TEST(TraceTest, Schema2FilesStillReadAndHaveNoStepResults) {
  Json json = Json::parse(EpisodeTraceToJson(EpisodeTrace{{MakeTrace()}, std::nullopt}));
  json["schema"] = 2;
  json["steps"][0].erase("result");
  json["steps"][0].erase("anchor");
  const EpisodeTrace read = ParseEpisodeTraceJson(json.dump(), "old.json");
  ASSERT_EQ(read.steps.size(), 1u);
  EXPECT_FALSE(read.steps[0].result.has_value());
  // A schema-3 step must say "result" (null or an object); a schema-2 one must not.
  ExpectEpisodeRefused([](Json& json) { json["steps"][0].erase("result"); },
                       "trace.json: steps[0]: missing field 'result'");
  json["steps"][0]["result"] = nullptr;
  try {
    ParseEpisodeTraceJson(json.dump(), "old.json");
    ADD_FAILURE() << "a schema-2 step with a result";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(), "old.json: steps[0]: unknown field 'result'");
  }
}

TEST(TraceTest, Schema3FilesStillReadAndHaveNoAnchor) {
  Json json = Json::parse(EpisodeTraceToJson(EpisodeTrace{{MakeTrace()}, std::nullopt}));
  json["schema"] = 3;
  json["steps"][0].erase("anchor");
  const EpisodeTrace read = ParseEpisodeTraceJson(json.dump(), "old.json");
  ASSERT_EQ(read.steps.size(), 1u);
  EXPECT_FALSE(read.steps[0].anchor.has_value());
  // A schema-4 step must say "anchor" (null or an object).
  ExpectEpisodeRefused([](Json& json) { json["steps"][0].erase("anchor"); },
                       "trace.json: steps[0]: missing field 'anchor'");
}

TEST(TraceTest, AnAnchorRoundTripsAndIsValidated) {
  Trace trace = MakeTrace();
  TraceAnchor anchor;
  anchor.camera = "front";
  anchor.segment_id = 3;
  anchor.probability = 0.25;
  anchor.centroid_W = Eigen::Vector3d(0.3, -0.1, 0.95);
  anchor.mean_W = Eigen::Vector3d(0.33, -0.1, 0.99);
  anchor.heatmap_target_W = Eigen::Vector3d(0.31, -0.12, 0.98);
  anchor.gated = true;
  trace.anchor = anchor;
  const EpisodeTrace episode{{trace}, std::nullopt};
  EXPECT_EQ(ParseEpisodeTraceJson(EpisodeTraceToJson(episode), "trace.json"), episode);
  ExpectEpisodeRefused(
      [&](Json& json) {
        json["steps"][0]["anchor"] = Json::parse(EpisodeTraceToJson(episode))["steps"][0]["anchor"];
        json["steps"][0]["anchor"]["camera"] = "ceiling";
      },
      "trace.json: steps[0].anchor.camera: camera 'ceiling' is not one of the step's views");
  ExpectEpisodeRefused(
      [&](Json& json) {
        json["steps"][0]["anchor"] = Json::parse(EpisodeTraceToJson(episode))["steps"][0]["anchor"];
        json["steps"][0]["anchor"]["probability"] = 1.5;
      },
      "trace.json: steps[0].anchor.probability: must be in [0, 1], got 1.5");
  ExpectEpisodeRefused(
      [&](Json& json) {
        json["steps"][0]["anchor"] = Json::parse(EpisodeTraceToJson(episode))["steps"][0]["anchor"];
        json["steps"][0]["anchor"].erase("gated");
      },
      "trace.json: steps[0].anchor: missing field 'gated'");
}

TEST(TraceTest, AStepResultRoundTripsAndIsValidated) {
  Trace trace = MakeTrace();
  TraceStepResult result;
  TraceAction reference = trace.action;
  reference.target_W += Eigen::Vector3d(0.01, -0.02, 0.0);
  reference.gripper_open = false;
  result.reference = reference;
  result.reference_phase = "plan";
  result.translation_error_mm = 22.4;
  result.rotation_error_deg = 3.5;
  result.gripper_agrees = false;
  result.executor = "off by 14 mm";
  result.executor_error_mm = 14.2;
  result.stuck = true;
  result.check = "door at 0.20 rad, needs >= 1.00";
  trace.result = result;
  const EpisodeTrace episode{{trace}, TraceOutcome{false, "no success after 25 steps", 25}};
  const EpisodeTrace read = ParseEpisodeTraceJson(EpisodeTraceToJson(episode), "trace.json");
  EXPECT_EQ(read, episode);
  // No reference (the expert had nothing left) is null.
  trace.result->reference.reset();
  trace.result->reference_phase = "done";
  EXPECT_EQ(ParseEpisodeTraceJson(EpisodeTraceToJson({{trace}, std::nullopt}), "t.json").steps[0],
            trace);
  ExpectEpisodeRefused(
      [](Json& json) {
        json["steps"][0]["result"] =
            Json::parse(R"({"reference":null,"reference_phase":"done","translation_error_mm":-1,)"
                        R"("rotation_error_deg":0,"gripper_agrees":true,"collision_agrees":true,)"
                        R"("executor":"reached","executor_error_mm":0,"stuck":false,"check":""})");
      },
      "trace.json: steps[0].result.translation_error_mm: negative");
}

TEST(TraceTest, RefusesInconsistentEpisodes) {
  ExpectEpisodeRefused([](Json& json) { json["steps"] = Json::array(); },
                       "trace.json: steps: no steps");
  ExpectEpisodeRefused(
      [](Json& json) {
        json["steps"].push_back(json["steps"][0]);  // step 3 twice
      },
      "trace.json: steps[1].step: 3 does not follow step 3");
  ExpectEpisodeRefused(
      [](Json& json) {
        json["steps"].push_back(json["steps"][0]);
        json["steps"][1]["step"] = 4;
        json["steps"][1]["task"] = "open_grill";
      },
      "trace.json: steps[1].task: 'open_grill' differs from steps[0]'s 'open_oven'");
  ExpectEpisodeRefused(
      [](Json& json) {
        json["outcome"] = Json{{"success", true}, {"reason", "ok"}, {"steps", 0}};
      },
      "trace.json: outcome.steps: 0 executed steps, fewer than the 1 traced");
  ExpectEpisodeRefused(
      [](Json& json) {
        json["outcome"] = Json{{"success", true}, {"reason", "ok"}};
      },
      "trace.json: outcome: missing field 'steps'");
  // Paths inside a step name the step.
  ExpectEpisodeRefused([](Json& json) { json["steps"][0]["views"][0]["heatmap"][5] = 0.25; },
                       "trace.json: steps[0].views[0].heatmap: sums to 0.75 (expected 1)");
}

TEST(TraceTest, RefusesBadLabelMapsAndImages) {
  ExpectRefused(
      [](Json& json) {
        json["views"][1]["labels"] = {0, 3};
      },
      "trace.json: views[1].labels: 3 pixels, expected 96x64");
  ExpectRefused(
      [](Json& json) {
        json["views"][1]["labels"] = {0, 3, 1};
      },
      "trace.json: views[1].labels: run-length pairs: odd number of values");
  ExpectRefused(
      [](Json& json) {
        json["views"][1]["labels"] = {-1, 7000};
      },
      "trace.json: views[1].labels[1]: runs cover more than the image's 6144 pixels");
  ExpectRefused(
      [](Json& json) {
        json["views"][1]["labels"] = {-1, 0};
      },
      "trace.json: views[1].labels[1]: run length must be positive, got 0");
  ExpectRefused(
      [](Json& json) {
        json["views"][1]["labels"] = {5, 6144};
      },
      "trace.json: views[1].labels: pixel (0, 0) has label 5, not -1 or a segment "
      "index < 3");
  // Segment 2's bbox is [90, 0, 95, 2]: pixel (0, 0) is outside it.
  ExpectRefused(
      [](Json& json) {
        json["views"][1]["labels"] = {2, 1, -1, 6143};
      },
      "trace.json: views[1].labels: pixel (0, 0) of segment 2 lies outside its bbox");
  ExpectRefused([](Json& json) { json["views"][1]["rgb_png_base64"] = "not base64!"; },
                "trace.json: views[1].rgb_png_base64: base64: base64 text length 11 is not a "
                "multiple of 4");
  ExpectRefused([](Json& json) { json["views"][1]["rgb_png_base64"] = "AAAA"; },
                "trace.json: views[1].rgb_png_base64: PNG: not a PNG file");
  // The depth image where the RGB belongs: wrong channels and bit depth.
  ExpectRefused(
      [](Json& json) { json["views"][1]["rgb_png_base64"] = json["views"][1]["depth_png_base64"]; },
      "trace.json: views[1].rgb_png_base64: 96x64, 1 channel(s), 16-bit; expected 96x64, 3 "
      "channel(s), 8-bit");
}

TEST(TraceTest, AnExpertStepHasSegmentsButNoBlocks) {
  Trace trace = MakeTrace();
  trace.model = kExpertTraceModel;
  trace.config = "";
  trace.schedule = "";
  for (TraceView& view : trace.views) {
    view.blocks.clear();
    view.heatmap_size = 0;
    view.heatmap.clear();
  }
  EXPECT_NO_THROW(ValidateTrace(trace, "expert"));
  EXPECT_EQ(ParseTraceJson(TraceToJson(trace), "expert.json"), trace);
  trace.views[0].blocks = MakeTrace().views[0].blocks;
  EXPECT_THROW(ValidateTrace(trace, "expert"), InputError);
}

TEST(TraceTest, RefusesMalformedJson) {
  const std::string json = TraceToJson(MakeTrace());
  for (const std::string& text :
       {json.substr(0, json.size() / 2), std::string("{\"model\":1,}"), std::string("")}) {
    try {
      ParseTraceJson(text, "trace.json");
      ADD_FAILURE() << "accepted " << text.substr(0, 40);
    } catch (const InputError& error) {
      const std::string message = error.what();
      EXPECT_EQ(message.rfind("trace.json: not valid JSON (parse error at line 1, column ", 0), 0u)
          << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
  try {
    ParseTraceJson("[1, 2]", "trace.json");
    ADD_FAILURE() << "accepted an array";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(), "trace.json: expected an object, got array");
  }
}

TEST(TraceTest, RefusesMissingUnknownAndMistypedFields) {
  ExpectRefused(
      [](Json& json) { json["views"][0]["blocks"][1]["tokens"][0].erase("goal_attention"); },
      "trace.json: views[0].blocks[1].tokens[0]: missing field 'goal_attention'");
  ExpectRefused([](Json& json) { json.erase("action"); }, "trace.json: missing field 'action'");
  ExpectRefused([](Json& json) { json["views"][1]["colour"] = "red"; },
                "trace.json: views[1]: unknown field 'colour'");
  ExpectRefused([](Json& json) { json["views"][0]["width"] = "96"; },
                "trace.json: views[0].width: expected an integer, got string");
  ExpectRefused([](Json& json) { json["views"][0]["width"] = 96.5; },
                "trace.json: views[0].width: expected an integer, got 96.5");
  ExpectRefused([](Json& json) { json["views"][0]["heatmap"][3] = nullptr; },
                "trace.json: views[0].heatmap[3]: expected a number, got null");
  ExpectRefused([](Json& json) { json["action"]["gripper_open"] = 1; },
                "trace.json: action.gripper_open: expected true or false, got 1");
  ExpectRefused([](Json& json) { json["action"]["quaternion_xyzw"].erase(3); },
                "trace.json: action.quaternion_xyzw: expected 4 values, got 3");
  ExpectRefused([](Json& json) { json["seed"] = -1; },
                "trace.json: seed: expected a non-negative integer, got -1");
  ExpectRefused([](Json& json) { json["views"][0]["blocks"][0]["kind"] = "squash"; },
                "trace.json: views[0].blocks[0].kind: unknown block kind 'squash' (known: plain, "
                "merge, prune)");
  ExpectRefused([](Json& json) { json["views"] = Json::object(); },
                "trace.json: views: expected an array, got object");
}

TEST(TraceTest, RefusesUnknownNames) {
  ExpectRefused([](Json& json) { json["model"] = "gpt"; },
                "trace.json: model: unknown model 'gpt' (known: default, clip, vlm, sam, merge, "
                "prune, gos)");
  ExpectRefused([](Json& json) { json["segment_source"] = "sam"; },
                "trace.json: segment_source: unknown segment source 'sam' (known: parts, auto, "
                "vlm, grid)");
  ExpectRefused([](Json& json) { json["variant"] = "hard"; },
                "trace.json: variant: unknown variant 'hard' (known: canonical, challenging, "
                "challenging_train)");
  ExpectRefused([](Json& json) { json["views"][1]["camera"] = "front"; },
                "trace.json: views[1].camera: camera 'front' appears twice");
}

TEST(TraceTest, RefusesInconsistentMembers) {
  ExpectRefused(
      [](Json& json) {
        json["views"][0]["blocks"][1]["tokens"][0]["members"] = {0, 31};
      },
      "trace.json: views[0].blocks[1].tokens[0].members: 31 is not a segment id");
  ExpectRefused(
      [](Json& json) {
        json["views"][0]["blocks"][1]["tokens"][1]["members"] = {2, 3};
      },
      "trace.json: views[0].blocks[1].tokens[1].members: segment 3 is also in tokens[0]");
  // Segment 1 was pruned in block 1: it cannot come back in block 2.
  ExpectRefused(
      [](Json& json) {
        json["views"][0]["blocks"][2]["tokens"][1]["members"] = {1, 2};
      },
      "trace.json: views[0].blocks[2].tokens[1].members: segment 1 was not alive "
      "before this block");
  ExpectRefused([](Json& json) { json["views"][0]["blocks"][0]["tokens"].erase(2); },
                "trace.json: views[0].blocks[0]: segment 2 is in no token and was not pruned");
  ExpectRefused(
      [](Json& json) {
        json["views"][0]["blocks"][0]["tokens"][0]["members"] = {3, 0};
      },
      "trace.json: views[0].blocks[0].tokens[0].members: not sorted ascending without "
      "repeats: [3, 0]");
  // A pruned token's members are its input's.
  ExpectRefused([](Json& json) { json["views"][0]["blocks"][1]["pruned"][0]["input"] = 0; },
                "trace.json: views[0].blocks[1].pruned[0].members: not the members of input 0 "
                "[0, 3]");
  ExpectRefused(
      [](Json& json) {
        json["views"][0]["blocks"][2]["tokens"] = Json::parse(R"([
        {"members": [2], "goal_attention": 0.4}, {"members": [0, 3], "goal_attention": 0.6}])");
      },
      "trace.json: views[0].blocks[2].tokens[0].members: a plain block keeps its tokens "
      "(expected [0, 3])");
}

TEST(TraceTest, RefusesInconsistentMergesHeatmapsAndActions) {
  ExpectRefused(
      [](Json& json) {
        json["views"][0]["blocks"][0]["groups"][0]["weights"] = {0.25, 0.7};
      },
      "trace.json: views[0].blocks[0].groups[0].weights: sum to 0.95 (expected 1)");
  ExpectRefused(
      [](Json& json) {
        json["views"][0]["blocks"][0]["groups"][0]["inputs"] = {0, 7};
      },
      "trace.json: views[0].blocks[0].groups[0].inputs: 7 is out of range (the block "
      "gets 5 tokens)");
  ExpectRefused(
      [](Json& json) {
        json["views"][0]["blocks"][0]["groups"][0]["inputs"] = {0, 2};
      },
      "trace.json: views[0].blocks[0].groups[0]: token 0's members are not the union "
      "of its inputs' members [0, 2]");
  ExpectRefused([](Json& json) { json["views"][0]["blocks"][0]["groups"][1]["weights"] = {1.0}; },
                "trace.json: views[0].blocks[0].groups[1].weights: 1 weights for 2 inputs");
  ExpectRefused([](Json& json) { json["views"][0]["blocks"][2]["kind"] = "merge"; },
                "trace.json: views[0].blocks[2].kind: 'merge', but the schedule 'B3,C2,A' has "
                "'plain' here");
  ExpectRefused([](Json& json) { json["views"][1]["blocks"].erase(2); },
                "trace.json: views[1].blocks: 2 blocks, but the schedule 'B3,C2,A' has 3");
  ExpectRefused([](Json& json) { json["views"][0]["heatmap_size"] = 5; },
                "trace.json: views[0].heatmap: 16 values, expected heatmap_size^2 = 25");
  ExpectRefused([](Json& json) { json["views"][0]["heatmap"][5] = 0.25; },
                "trace.json: views[0].heatmap: sums to 0.75 (expected 1)");
  ExpectRefused(
      [](Json& json) {
        json["views"][0]["argmax_px"] = {97.0, 3.0};
      },
      "trace.json: views[0].argmax_px: (97, 3) is outside the 96x64 image");
  ExpectRefused([](Json& json) { json["views"][0]["segments"][1]["id"] = 7; },
                "trace.json: views[0].segments[1].id: 7, expected 1 (ids are 0..n-1 in order)");
  ExpectRefused(
      [](Json& json) {
        json["views"][0]["segments"][4]["bbox_px"] = {60, 0, 97, 3};
      },
      "trace.json: views[0].segments[4].bbox_px: [60, 0, 97, 3] is not a box in the "
      "96x64 image");
  ExpectRefused(
      [](Json& json) { json["views"][0]["blocks"][0]["tokens"][1]["goal_attention"] = 1.5; },
      "trace.json: views[0].blocks[0].tokens[1].goal_attention: must be in [0, 1], "
      "got 1.5");
  ExpectRefused(
      [](Json& json) {
        json["action"]["quaternion_xyzw"] = {0.0, 0.0, 0.0, 2.0};
      },
      "trace.json: action.quaternion_xyzw: norm 2 (expected 1)");
}

TEST(TraceTest, WriteRefusesAnInconsistentTraceAndLeavesNoFile) {
  Trace trace = MakeTrace();
  trace.views[0].blocks[0].groups[0].weights = {0.5, 0.75};
  trace.action.target_W.x() = std::nan("");
  testing::TempDir dir;
  const auto path = dir.path() / "trace.json";
  try {
    WriteTrace(path, EpisodeTrace{{trace}, std::nullopt});
    ADD_FAILURE() << "wrote an inconsistent trace";
  } catch (const InputError& error) {
    EXPECT_EQ(error.what(), path.string() +
                                ": steps[0].views[0].blocks[0].groups[0].weights: sum to 1.25 "
                                "(expected 1)");
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  trace = MakeTrace();
  trace.action.target_W.x() = std::nan("");
  EXPECT_THROW(WriteTrace(path, EpisodeTrace{{trace}, std::nullopt}), InputError);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(TraceTest, ReadNamesTheFile) {
  testing::TempDir dir;
  const auto missing = dir.path() / "missing.json";
  try {
    ReadTrace(missing);
    ADD_FAILURE() << "read a missing file";
  } catch (const InputError& error) {
    EXPECT_EQ(error.what(), missing.string() + ": cannot open");
  }
  const auto path = dir.Write("bad.json", "{\"schema\": 1}");
  try {
    ReadTrace(path);
    ADD_FAILURE() << "read schema 1";
  } catch (const InputError& error) {
    EXPECT_EQ(error.what(), path.string() + ": trace schema 1 is not supported (expected 4)");
  }
}

}  // namespace
}  // namespace gos
