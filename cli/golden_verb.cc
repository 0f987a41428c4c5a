// gos golden: compares two image sets (frames, `gos render` outputs: 8-bit RGB and 16-bit depth
// and segmentation PNGs) under explicit tolerances -- the comparison of the project's own golden
// tests (studio/golden.h). On a mismatch: expected / actual / diff images and a self-contained
// report.html in --report; --update accepts the actual set; --junit writes one test case per
// image.
//
// Exit codes: 0 every image matches (or --update accepted the set); 1 an image differs beyond
// the tolerance; 2 bad input -- a set missing or empty, an image on one side only, a file that
// is not a PNG, sizes that differ -- one line each on stderr (bad input outranks a mismatch).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/junit_xml.h"
#include "cli/output_paths.h"
#include "cli/verbs.h"
#include "studio/golden.h"

namespace gos {
namespace {

namespace fs = std::filesystem;

struct GoldenArgs {
  fs::path expected;  // folder (or one PNG) of the expected images
  fs::path actual;    // folder (or one PNG) of the actual images
  GoldenTolerance tolerance;
  fs::path report = "golden-report";  // artefacts and report.html on a mismatch
  bool update = false;                // accept the actual set as the expected one
  fs::path junit;                     // JUnit XML; empty: none
};

JunitCase CaseOf(const GoldenImageResult& image) {
  JunitCase test_case;
  test_case.classname = "gos.golden";
  test_case.name = image.name;
  switch (image.status) {
    case GoldenImageResult::Status::kPassed:
      break;
    case GoldenImageResult::Status::kDiffers:
      test_case.status = JunitCase::Status::kFailed;
      test_case.type = "mismatch";
      test_case.message = image.comparison.message;
      break;
    case GoldenImageResult::Status::kBadInput:
      test_case.status = JunitCase::Status::kError;
      test_case.type = "bad input";
      test_case.message = image.problem;
      break;
  }
  return test_case;
}

void WriteJunit(const GoldenArgs& args, const GoldenSetResult& result, double seconds) {
  if (args.junit.empty()) return;
  JunitSuite suite{"gos golden " + args.actual.string(), {}, seconds};
  for (const GoldenImageResult& image : result.images) suite.cases.push_back(CaseOf(image));
  if (!result.problem.empty()) {
    JunitCase whole{"gos.golden", args.actual.string(), 0, JunitCase::Status::kError,
                    "bad input",  result.problem,       ""};
    suite.cases.push_back(whole);
  }
  WriteJunitXml(args.junit, "gos golden", {suite});
}

int RunUpdate(const GoldenArgs& args) {
  const size_t written = AcceptImageSet(args.actual, args.expected);
  std::printf("gos golden: accepted %zu image(s) from %s into %s\n", written, args.actual.c_str(),
              args.expected.c_str());
  return 0;
}

int RunGolden(const GoldenArgs& args) {
  if (!args.junit.empty()) CheckWritableOutputFile(args.junit, "--junit");
  if (args.update) return RunUpdate(args);
  const auto start = std::chrono::steady_clock::now();
  const GoldenSetResult result = CompareImageSets(args.expected, args.actual, args.tolerance);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteJunit(args, result, seconds);
  if (!result.problem.empty()) {
    std::fprintf(stderr, "gos golden: %s\n", result.problem.c_str());
    return kExitBadInput;
  }
  for (const GoldenImageResult& image : result.images) {
    if (image.status == GoldenImageResult::Status::kBadInput) {
      std::fprintf(stderr, "gos golden: %s\n", image.problem.c_str());
    } else if (image.status == GoldenImageResult::Status::kDiffers) {
      std::printf("gos golden: %s differs: %s\n", image.name.c_str(),
                  image.comparison.message.c_str());
    }
  }
  const int differing = result.Count(GoldenImageResult::Status::kDiffers);
  const int bad = result.Count(GoldenImageResult::Status::kBadInput);
  std::printf(
      "gos golden: %zu image(s): %d match, %d differ, %d bad input (tolerance: channel "
      "difference %d, %g of the pixels)\n",
      result.images.size(), result.Count(GoldenImageResult::Status::kPassed), differing, bad,
      args.tolerance.max_channel_difference, args.tolerance.max_differing_fraction);
  if (result.AllPassed()) return 0;
  const fs::path report = WriteGoldenSetReport(args.report, result);
  std::printf("gos golden: report %s\n", report.c_str());
  return bad > 0 ? kExitBadInput : kExitFailure;
}

VerbRunner AddGoldenFlags(CLI::App* command) {
  const auto args = std::make_shared<GoldenArgs>();
  command->add_option("--expected", args->expected, "folder (or PNG file) of expected images")
      ->required();
  command->add_option("--actual", args->actual, "folder (or PNG file) of actual images")
      ->required();
  command
      ->add_option("--max-channel-diff", args->tolerance.max_channel_difference,
                   "a pixel differs when a channel differs by more than N, in the image's units "
                   "(0..255 for 8-bit, 0..65535 for 16-bit: depth mm, part ids)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  command
      ->add_option("--max-diff-fraction", args->tolerance.max_differing_fraction,
                   "an image fails when more than this fraction (0..1) of its pixels differ")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  command
      ->add_option("--report", args->report,
                   "folder for expected/actual/diff images and report.html on a mismatch")
      ->capture_default_str();
  command->add_flag("--update", args->update,
                    "accept the actual set: copy it over the expected one (stale images removed)");
  command->add_option("--junit", args->junit, "JUnit XML file: one test case per image");
  return [args] { return RunGolden(*args); };
}

}  // namespace

Verb GoldenVerb() {
  return {"golden",
          "compare image sets (frames, gos render outputs) under explicit tolerances; diff "
          "images and report.html on a mismatch; --update accepts the actual set",
          AddGoldenFlags};
}

}  // namespace gos
