// Sections: 1. classification; 2. JSON; 3. merge; 4. the HTML report; 5. the run.
#include "policy/diagnosis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/file_io.h"
#include "base/html_escape.h"
#include "base/text_file.h"
#include "scenes/camera_rig.h"

namespace gos {

namespace {

using Json = nlohmann::ordered_json;
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

}  // namespace

bool DiagnosedStep::operator==(const DiagnosedStep& other) const {
  const auto same_action = [](const KeyframeAction& a, const KeyframeAction& b) {
    return a.X_WorldTcp.isApprox(b.X_WorldTcp, 1e-9) && a.gripper_open == b.gripper_open &&
           a.ignore_collisions == b.ignore_collisions;
  };
  const StepDiagnosis &a = diagnosis, &b = other.diagnosis;
  return step == other.step && same_action(proposed, other.proposed) &&
         a.has_reference == b.has_reference &&
         (!a.has_reference || same_action(a.reference, b.reference)) &&
         a.reference_phase == b.reference_phase && a.executor == b.executor && a.stuck == b.stuck &&
         check_reason == other.check_reason && anchor == other.anchor;
}

std::optional<DiagnosedAnchor> AnchorOfStep(const ProposedAction& proposed) {
  if (proposed.output == nullptr || proposed.sample == nullptr) return std::nullopt;
  const PolicySampleOutput& output = *proposed.output;
  if (output.anchor_best < 0 || output.anchor_best >= static_cast<int>(output.anchors.size())) {
    return std::nullopt;
  }
  const AnchorCandidate& best = output.anchors[output.anchor_best];
  DiagnosedAnchor anchor;
  anchor.camera = best.view < static_cast<int>(kCameraNames.size()) ? kCameraNames[best.view] : "?";
  anchor.segment = "segment " + std::to_string(best.segment_id);
  if (best.view < static_cast<int>(proposed.sample->views.size())) {
    for (const Segment& segment : proposed.sample->views[best.view].segments) {
      if (segment.id == best.segment_id && !segment.name.empty()) anchor.segment = segment.name;
    }
  }
  anchor.probability = best.probability;
  anchor.gated = output.anchor_gated;
  return anchor;
}

// ---- 1. Classification --------------------------------------------------------------------------

void ClassifyFailure(DiagnosedEpisode* episode) {
  episode->first_failing_step = -1;
  for (const DiagnosedStep& step : episode->steps) {
    const StepDiagnosis& d = step.diagnosis;
    const bool off =
        d.has_reference && (d.translation_error_m > kFailingTranslationM ||
                            d.rotation_error_rad > kFailingRotationRad || !d.gripper_agrees);
    if (off || d.executor != "reached") {
      episode->first_failing_step = step.step;
      break;
    }
  }
  const std::string& reason = episode->result.reason;
  if (episode->result.success) {
    episode->cause = "success";
    return;
  }
  if (reason.find("unreachable pose") != std::string::npos) {
    episode->cause = "unreachable";
  } else if (reason.find("knocked") != std::string::npos) {
    episode->cause = "knocked";
  } else if (reason.find("non-finite") != std::string::npos) {
    episode->cause = "non-finite";
  } else {
    int run = 0, longest = 0;
    for (const DiagnosedStep& step : episode->steps) {
      run = step.diagnosis.stuck ? run + 1 : 0;
      longest = std::max(longest, run);
    }
    episode->cause = "step limit";
    if (longest >= 3) {
      episode->cause = "stuck";
    } else if (episode->first_failing_step >= 0) {
      const StepDiagnosis& d = episode->steps[episode->first_failing_step].diagnosis;
      if (!d.gripper_agrees) {
        episode->cause = "gripper";
      } else if (d.translation_error_m > 0.05) {
        episode->cause = "far target";
      } else if (d.translation_error_m > kFailingTranslationM) {
        episode->cause = "imprecise target";
      } else if (d.rotation_error_rad > kFailingRotationRad) {
        episode->cause = "rotation";
      }
    }
  }
}

// ---- 2. JSON ------------------------------------------------------------------------------------

namespace {

Json ActionJson(const KeyframeAction& action) {
  const Eigen::Vector3d p = action.X_WorldTcp.translation();
  Eigen::Quaterniond q(action.X_WorldTcp.linear());
  if (q.w() < 0) q.coeffs() *= -1;
  return {{"target", {p.x(), p.y(), p.z()}},
          {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}},
          {"gripper_open", action.gripper_open},
          {"ignore_collisions", action.ignore_collisions}};
}

template <typename T>
T Field(const Json& json, const char* key, const std::string& where) {
  if (!json.is_object() || !json.contains(key)) throw InputError(where + ": missing '" + key + "'");
  try {
    return json.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(where + "." + key + ": wrong type");
  }
}

KeyframeAction ParseAction(const Json& json, const std::string& where) {
  const std::vector<double> p = Field<std::vector<double>>(json, "target", where);
  const std::vector<double> q = Field<std::vector<double>>(json, "quaternion_xyzw", where);
  if (p.size() != 3 || q.size() != 4) throw InputError(where + ": target or quaternion size");
  for (double v : p) {
    if (!std::isfinite(v)) throw InputError(where + ".target: not finite");
  }
  Eigen::Quaterniond rotation(q[3], q[0], q[1], q[2]);
  if (!(rotation.norm() > 0.5 && rotation.norm() < 2)) {
    throw InputError(where + ".quaternion_xyzw: not a unit quaternion");
  }
  KeyframeAction action;
  action.X_WorldTcp.linear() = rotation.normalized().toRotationMatrix();
  action.X_WorldTcp.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  action.gripper_open = Field<bool>(json, "gripper_open", where);
  action.ignore_collisions = Field<bool>(json, "ignore_collisions", where);
  return action;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

std::string DiagnosisJson(const DiagnosisResults& results) {
  Json json;
  json["format"] = kDiagnosisFormat;
  json["model"] = results.model;
  json["checkpoint"] = results.checkpoint;
  json["shard"] = results.shard;
  json["max_steps"] = results.max_steps;
  json["camera_size_px"] = results.camera_size_px;
  Json episodes = Json::array();
  std::map<std::string, std::vector<const DiagnosedEpisode*>> by_task;
  for (const DiagnosedEpisode& episode : results.episodes) {
    by_task[episode.result.task].push_back(&episode);
    Json trace = Json::array();
    for (const DiagnosedStep& step : episode.steps) {
      const StepDiagnosis& d = step.diagnosis;
      trace.push_back({{"step", step.step},
                       {"proposed", ActionJson(step.proposed)},
                       {"reference", d.has_reference ? ActionJson(d.reference) : Json()},
                       {"reference_phase", d.reference_phase},
                       {"translation_error_mm", d.translation_error_m * 1000},
                       {"rotation_error_deg", d.rotation_error_rad * kRadToDeg},
                       {"gripper_agrees", d.gripper_agrees},
                       {"collision_agrees", d.collision_agrees},
                       {"executor", d.executor},
                       {"executor_error_mm", d.executor_error_m * 1000},
                       {"stuck", d.stuck},
                       {"check", step.check_reason},
                       {"anchor", step.anchor ? Json{{"camera", step.anchor->camera},
                                                     {"segment", step.anchor->segment},
                                                     {"probability", step.anchor->probability},
                                                     {"gated", step.anchor->gated}}
                                              : Json()}});
    }
    const EvalEpisodeResult& r = episode.result;
    episodes.push_back({{"task", r.task},
                        {"variant", VariantName(r.variant)},
                        {"seed", r.seed},
                        {"success", r.success},
                        {"reason", r.reason},
                        {"steps", r.steps},
                        {"wall_s", r.wall_s},
                        {"first_failing_step", episode.first_failing_step},
                        {"cause", episode.cause},
                        {"trace", trace}});
  }
  json["episodes"] = episodes;
  Json tasks = Json::object();
  for (const auto& [task, list] : by_task) {
    int successes = 0;
    std::vector<double> step0;
    Json causes = Json::object();
    for (const DiagnosedEpisode* episode : list) {
      successes += episode->result.success;
      if (!episode->steps.empty() && episode->steps[0].diagnosis.has_reference) {
        step0.push_back(episode->steps[0].diagnosis.translation_error_m * 1000);
      }
      causes[episode->cause] = causes.value(episode->cause, 0) + 1;
    }
    tasks[task] = {{"episodes", list.size()},
                   {"successes", successes},
                   {"success_rate", static_cast<double>(successes) / list.size()},
                   {"median_step0_translation_error_mm", Median(step0)},
                   {"causes", causes}};
  }
  json["summary"] = {{"tasks", tasks}};
  return json.dump(1) + "\n";
}

DiagnosisResults ParseDiagnosisJson(const std::string& text, const std::string& source_name) {
  Json json;
  try {
    json = Json::parse(text);
  } catch (const nlohmann::json::exception&) {
    throw InputError(source_name + ": not valid JSON");
  }
  const std::string& s = source_name;
  if (Field<std::string>(json, "format", s) != kDiagnosisFormat) {
    throw InputError(s + ": format is not " + kDiagnosisFormat);
  }
  DiagnosisResults results;
  results.model = Field<std::string>(json, "model", s);
  results.checkpoint = Field<std::string>(json, "checkpoint", s);
  results.shard = Field<std::string>(json, "shard", s);
  results.max_steps = Field<int>(json, "max_steps", s);
  results.camera_size_px = Field<int>(json, "camera_size_px", s);
  const Json& episodes = json.at("episodes");
  if (!episodes.is_array()) throw InputError(s + ": episodes is not a list");
  for (size_t e = 0; e < episodes.size(); ++e) {
    const std::string where = s + ": episodes[" + std::to_string(e) + "]";
    const Json& item = episodes[e];
    DiagnosedEpisode episode;
    EvalEpisodeResult& r = episode.result;
    r.task = Field<std::string>(item, "task", where);
    r.variant = ParseVariant(Field<std::string>(item, "variant", where));
    r.seed = Field<uint64_t>(item, "seed", where);
    r.success = Field<bool>(item, "success", where);
    r.reason = Field<std::string>(item, "reason", where);
    r.steps = Field<int>(item, "steps", where);
    r.wall_s = Field<double>(item, "wall_s", where);
    episode.first_failing_step = Field<int>(item, "first_failing_step", where);
    episode.cause = Field<std::string>(item, "cause", where);
    const Json& trace = item.at("trace");
    for (size_t t = 0; t < trace.size(); ++t) {
      const std::string at = where + ".trace[" + std::to_string(t) + "]";
      const Json& j = trace[t];
      DiagnosedStep step;
      step.step = Field<int>(j, "step", at);
      step.proposed = ParseAction(j.at("proposed"), at + ".proposed");
      StepDiagnosis& d = step.diagnosis;
      d.has_reference = !j.at("reference").is_null();
      if (d.has_reference) d.reference = ParseAction(j.at("reference"), at + ".reference");
      d.reference_phase = Field<std::string>(j, "reference_phase", at);
      d.translation_error_m = Field<double>(j, "translation_error_mm", at) / 1000;
      d.rotation_error_rad = Field<double>(j, "rotation_error_deg", at) / kRadToDeg;
      d.gripper_agrees = Field<bool>(j, "gripper_agrees", at);
      d.collision_agrees = Field<bool>(j, "collision_agrees", at);
      d.executor = Field<std::string>(j, "executor", at);
      d.executor_error_m = Field<double>(j, "executor_error_mm", at) / 1000;
      d.stuck = Field<bool>(j, "stuck", at);
      step.check_reason = Field<std::string>(j, "check", at);
      // Files written before 2026-12-22 have no "anchor".
      if (j.contains("anchor") && !j.at("anchor").is_null()) {
        const std::string a = at + ".anchor";
        const Json& anchor = j.at("anchor");
        step.anchor = DiagnosedAnchor{
            Field<std::string>(anchor, "camera", a), Field<std::string>(anchor, "segment", a),
            Field<double>(anchor, "probability", a), Field<bool>(anchor, "gated", a)};
      }
      episode.steps.push_back(step);
    }
    results.episodes.push_back(std::move(episode));
  }
  return results;
}

// ---- 3. Merge -----------------------------------------------------------------------------------

DiagnosisResults MergeDiagnosis(const std::vector<DiagnosisResults>& parts,
                                const std::vector<std::string>& names) {
  GOS_CHECK(!parts.empty() && parts.size() == names.size());
  DiagnosisResults merged = parts[0];
  merged.shard = "merged";
  merged.episodes.clear();
  std::map<std::tuple<std::string, int, uint64_t>, std::string> seen;
  for (size_t i = 0; i < parts.size(); ++i) {
    const DiagnosisResults& part = parts[i];
    if (part.model != merged.model || part.checkpoint != merged.checkpoint ||
        part.max_steps != merged.max_steps || part.camera_size_px != merged.camera_size_px) {
      throw InputError(names[i] + ": another run than " + names[0] +
                       " (model, checkpoint, max_steps or camera size differ)");
    }
    for (const DiagnosedEpisode& episode : part.episodes) {
      const auto key = std::make_tuple(
          episode.result.task, static_cast<int>(episode.result.variant), episode.result.seed);
      if (auto it = seen.find(key); it != seen.end()) {
        throw InputError(names[i] + ": episode " + episode.result.task + " seed " +
                         std::to_string(episode.result.seed) + " is also in " + it->second);
      }
      seen[key] = names[i];
      merged.episodes.push_back(episode);
    }
  }
  std::vector<EvalEpisodeResult> order;
  for (const DiagnosedEpisode& e : merged.episodes) order.push_back(e.result);
  SortEpisodes(&order);
  std::vector<DiagnosedEpisode> sorted;
  for (const EvalEpisodeResult& r : order) {
    for (const DiagnosedEpisode& e : merged.episodes) {
      if (e.result.task == r.task && e.result.variant == r.variant && e.result.seed == r.seed) {
        sorted.push_back(e);
        break;
      }
    }
  }
  merged.episodes = std::move(sorted);
  return merged;
}

// ---- 5. The run --------------------------------------------------------------------------------

namespace {

std::filesystem::path ShardFile(const std::filesystem::path& dir, Shard shard) {
  return dir /
         ("shard_" + std::to_string(shard.index) + "_of_" + std::to_string(shard.count) + ".json");
}

}  // namespace

DiagnosisResults RunDiagnosis(const std::vector<EvalEpisodeSpec>& plan, ActionSource& source,
                              const DiagnoseRunOptions& options, bool* wrote_report) {
  if (wrote_report) *wrote_report = false;
  CreateOutputDirectory(options.out_dir);
  const std::filesystem::path shard_file = ShardFile(options.out_dir, options.shard);
  DiagnosisResults results;
  results.model = options.model;
  results.checkpoint = options.checkpoint;
  results.shard = std::to_string(options.shard.index) + "/" + std::to_string(options.shard.count);
  results.max_steps = options.eval.max_steps;
  results.camera_size_px = options.eval.scene.camera_size_px;
  // Resume: the episodes this shard's file already holds (same run settings) are kept.
  if (std::filesystem::exists(shard_file)) {
    DiagnosisResults previous = ParseDiagnosisJson(ReadTextFile(shard_file), shard_file.string());
    if (previous.model != results.model || previous.checkpoint != results.checkpoint ||
        previous.max_steps != results.max_steps ||
        previous.camera_size_px != results.camera_size_px) {
      throw InputError(shard_file.string() +
                       ": holds another run (model, checkpoint, max_steps or camera size "
                       "differ); use another --out");
    }
    results.episodes = std::move(previous.episodes);
  }
  const std::vector<EvalEpisodeSpec> mine = SelectShard(plan, options.shard);
  const auto done = [&](const EvalEpisodeSpec& spec) {
    for (const DiagnosedEpisode& e : results.episodes) {
      if (e.result.task == spec.task && e.result.variant == spec.variant &&
          e.result.seed == spec.seed) {
        return true;
      }
    }
    return false;
  };
  EvalOptions eval = options.eval;
  eval.reference = true;
  int finished = 0;
  for (const EvalEpisodeSpec& spec : mine) {
    if (done(spec)) {
      ++finished;
      continue;
    }
    DiagnosedEpisode episode;
    const auto user_on_step = options.eval.on_step;
    eval.on_step = [&](const TaskScene& task_scene, const EvalStep& step) {
      episode.steps.push_back({step.step, step.proposed.action, step.diagnosis, step.check.reason,
                               AnchorOfStep(step.proposed)});
      if (user_on_step) user_on_step(task_scene, step);
    };
    episode.result = RunEvalEpisode(spec, source, eval);
    ClassifyFailure(&episode);
    results.episodes.push_back(std::move(episode));
    WriteTextFileAtomically(shard_file, DiagnosisJson(results));
    ++finished;
    if (options.on_episode) {
      options.on_episode(finished, static_cast<int>(mine.size()), results.episodes.back());
    }
  }
  WriteTextFileAtomically(shard_file, DiagnosisJson(results));

  // Every shard complete: the merged diagnosis and the report.
  std::vector<DiagnosisResults> parts;
  std::vector<std::string> names;
  size_t episodes = 0;
  for (int i = 0; i < options.shard.count; ++i) {
    const std::filesystem::path file = ShardFile(options.out_dir, {i, options.shard.count});
    if (!std::filesystem::exists(file)) return results;
    parts.push_back(ParseDiagnosisJson(ReadTextFile(file), file.string()));
    names.push_back(file.string());
    episodes += parts.back().episodes.size();
  }
  if (episodes < plan.size()) return results;  // another shard is still running
  DiagnosisResults merged = MergeDiagnosis(parts, names);
  merged.shard = options.shard.count == 1 ? "0/1" : "merged";
  WriteTextFileAtomically(options.out_dir / "diagnosis.json", DiagnosisJson(merged));
  WriteTextFileAtomically(options.out_dir / "report.html", DiagnosisReportHtml(merged));
  if (wrote_report) *wrote_report = true;
  return merged;
}

}  // namespace gos
