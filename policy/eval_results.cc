// results.json of gos eval (policy/evaluation.h section 5): the writer, the reader, the merge
// of shards. The episodes themselves: policy/evaluation.cc.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/file_io.h"
#include "base/json_limits.h"
#include "policy/evaluation.h"
#include "scenes/task.h"

namespace gos {

namespace {

using Json = nlohmann::ordered_json;

int TaskOrder(const std::string& task) {
  const auto& tasks = AllTasks();
  for (size_t i = 0; i < tasks.size(); ++i) {
    if (tasks[i]->name() == task) return static_cast<int>(i);
  }
  return static_cast<int>(tasks.size());
}

Json StatsJson(const std::vector<EvalEpisodeResult>& episodes) {
  const SuccessStats stats = Aggregate(episodes);
  Json json;
  json["episodes"] = stats.episodes;
  json["successes"] = stats.successes;
  json["success_rate"] = stats.success_rate;
  json["ci95"] = {stats.ci95_low, stats.ci95_high};
  json["mean_wall_s"] = stats.mean_wall_s;
  return json;
}

// Episodes grouped by task, in the sorted episodes' order.
std::vector<std::pair<std::string, std::vector<EvalEpisodeResult>>> ByTask(
    const std::vector<EvalEpisodeResult>& sorted) {
  std::vector<std::pair<std::string, std::vector<EvalEpisodeResult>>> groups;
  for (const EvalEpisodeResult& episode : sorted) {
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const auto& group) { return group.first == episode.task; });
    if (it == groups.end()) {
      groups.push_back({episode.task, {}});
      it = groups.end() - 1;
    }
    it->second.push_back(episode);
  }
  return groups;
}

Json TasksJson(const std::vector<EvalEpisodeResult>& sorted) {
  Json tasks = Json::object();
  for (const auto& [task, episodes] : ByTask(sorted)) tasks[task] = StatsJson(episodes);
  return tasks;
}

Json AggregatesJson(const std::vector<EvalEpisodeResult>& sorted) {
  Json aggregates;
  aggregates["overall"] = StatsJson(sorted);
  double rate_sum = 0;
  const auto groups = ByTask(sorted);
  for (const auto& group : groups) rate_sum += Aggregate(group.second).success_rate;
  aggregates["mean_task_success_rate"] = groups.empty() ? 0.0 : rate_sum / groups.size();
  aggregates["tasks"] = TasksJson(sorted);
  Json variants = Json::object();
  for (const Variant variant :
       {Variant::kCanonical, Variant::kChallenging, Variant::kChallengingTrain}) {
    std::vector<EvalEpisodeResult> of_variant;
    for (const EvalEpisodeResult& episode : sorted) {
      if (episode.variant == variant) of_variant.push_back(episode);
    }
    if (of_variant.empty()) continue;
    variants[VariantName(variant)] = {{"overall", StatsJson(of_variant)},
                                      {"tasks", TasksJson(of_variant)}};
  }
  aggregates["variants"] = variants;
  return aggregates;
}

// Field readers that name the source and the field.
const Json& Field(const Json& object, const char* name, const std::string& where) {
  if (!object.is_object() || !object.contains(name)) {
    throw InputError(where + ": missing field '" + name + "'");
  }
  return object[name];
}

std::string StringField(const Json& object, const char* name, const std::string& where) {
  const Json& value = Field(object, name, where);
  if (!value.is_string()) throw InputError(where + ": '" + name + "' is not a string");
  return value.get<std::string>();
}

int IntField(const Json& object, const char* name, const std::string& where) {
  const Json& value = Field(object, name, where);
  if (!value.is_number_integer() || value.get<int64_t>() < 0 ||
      value.get<int64_t>() > (int64_t{1} << 30)) {
    throw InputError(where + ": '" + name + "' is not a non-negative integer");
  }
  return value.get<int>();
}

double NonNegativeNumber(const Json& object, const char* name, const std::string& where) {
  const Json& value = Field(object, name, where);
  if (!value.is_number() || value.get<double>() < 0) {
    throw InputError(where + ": '" + name + "' is not a non-negative number");
  }
  return value.get<double>();
}

}  // namespace

void SortEpisodes(std::vector<EvalEpisodeResult>* episodes) {
  std::stable_sort(episodes->begin(), episodes->end(),
                   [](const EvalEpisodeResult& a, const EvalEpisodeResult& b) {
                     return std::make_tuple(TaskOrder(a.task), a.task, a.variant, a.seed) <
                            std::make_tuple(TaskOrder(b.task), b.task, b.variant, b.seed);
                   });
}

std::string EvalResultsJson(const EvalResults& results) {
  std::vector<EvalEpisodeResult> sorted = results.episodes;
  SortEpisodes(&sorted);
  Json json;
  json["format"] = kEvalResultsFormat;
  json["model"] = results.model;
  json["config"] = results.config;
  json["checkpoint"] = results.checkpoint;
  json["shard"] = results.shard;
  json["max_steps"] = results.max_steps;
  json["camera_size_px"] = results.camera_size_px;
  json["complete"] = results.complete;
  if (results.sweep) {
    json["sweep"] = {{"tasks", results.sweep->tasks},
                     {"variant", VariantName(results.sweep->variant)},
                     {"episodes_per_task", results.sweep->episodes_per_task},
                     {"seed", results.sweep->seed}};
  }
  Json episodes = Json::array();
  for (const EvalEpisodeResult& episode : sorted) {
    episodes.push_back({{"task", episode.task},
                        {"variant", VariantName(episode.variant)},
                        {"seed", episode.seed},
                        {"success", episode.success},
                        {"reason", episode.reason},
                        {"steps", episode.steps},
                        {"physics_steps", episode.physics_steps},
                        {"wall_s", episode.wall_s},
                        {"action_s", episode.action_s},
                        {"execute_s", episode.execute_s}});
  }
  json["episodes"] = episodes;
  json["aggregates"] = AggregatesJson(sorted);
  return json.dump(2) + "\n";
}

EvalResults ParseEvalResultsJson(const std::string& text, const std::string& source_name) {
  CheckJsonText(text, source_name);
  const Json json = Json::parse(text, nullptr, false);
  if (json.is_discarded()) throw InputError(source_name + ": not valid JSON");
  if (!json.is_object()) throw InputError(source_name + ": not a JSON object");
  const std::string format = StringField(json, "format", source_name);
  if (format != kEvalResultsFormat) {
    throw InputError(source_name + ": format '" + format + "', expected '" + kEvalResultsFormat +
                     "'");
  }
  EvalResults results;
  results.model = StringField(json, "model", source_name);
  results.config = StringField(json, "config", source_name);
  results.checkpoint = StringField(json, "checkpoint", source_name);
  results.shard = StringField(json, "shard", source_name);
  results.max_steps = IntField(json, "max_steps", source_name);
  results.camera_size_px = IntField(json, "camera_size_px", source_name);
  if (json.contains("complete")) {
    if (!json.at("complete").is_boolean()) {
      throw InputError(source_name + ": 'complete' is not true or false");
    }
    results.complete = json.at("complete").get<bool>();
  }
  if (json.contains("sweep")) {
    const std::string where = source_name + ": sweep";
    const Json& item = json["sweep"];
    if (!item.is_object()) throw InputError(where + ": not an object");
    EvalSweep sweep;
    const Json& tasks = Field(item, "tasks", where);
    if (!tasks.is_array() || tasks.empty()) throw InputError(where + ": 'tasks' is not a list");
    for (const Json& task : tasks) {
      if (!task.is_string()) throw InputError(where + ": 'tasks' holds a non-string");
      sweep.tasks.push_back(task.get<std::string>());
    }
    try {
      sweep.variant = ParseVariant(StringField(item, "variant", where));
    } catch (const InputError& error) {
      throw InputError(where + ": " + error.what());
    }
    sweep.episodes_per_task = IntField(item, "episodes_per_task", where);
    const Json& seed = Field(item, "seed", where);
    if (!seed.is_number_unsigned())
      throw InputError(where + ": 'seed' is not a non-negative integer");
    sweep.seed = seed.get<uint64_t>();
    results.sweep = std::move(sweep);
  }
  const Json& episodes = Field(json, "episodes", source_name);
  if (!episodes.is_array()) throw InputError(source_name + ": 'episodes' is not a list");
  for (size_t i = 0; i < episodes.size(); ++i) {
    const std::string where = source_name + ": episodes[" + std::to_string(i) + "]";
    const Json& item = episodes[i];
    if (!item.is_object()) throw InputError(where + ": not an object");
    EvalEpisodeResult episode;
    episode.task = StringField(item, "task", where);
    const std::string variant = StringField(item, "variant", where);
    try {
      episode.variant = ParseVariant(variant);
    } catch (const InputError& error) {
      throw InputError(where + ": " + error.what());
    }
    const Json& seed = Field(item, "seed", where);
    if (!seed.is_number_unsigned()) {
      throw InputError(where + ": 'seed' is not a non-negative integer");
    }
    episode.seed = seed.get<uint64_t>();
    const Json& success = Field(item, "success", where);
    if (!success.is_boolean()) throw InputError(where + ": 'success' is not true or false");
    episode.success = success.get<bool>();
    episode.reason = StringField(item, "reason", where);
    episode.steps = IntField(item, "steps", where);
    if (episode.steps > results.max_steps) {
      throw InputError(where + ": " + std::to_string(episode.steps) +
                       " steps, more than max_steps " + std::to_string(results.max_steps));
    }
    episode.physics_steps = IntField(item, "physics_steps", where);
    episode.wall_s = NonNegativeNumber(item, "wall_s", where);
    episode.action_s = NonNegativeNumber(item, "action_s", where);
    episode.execute_s = NonNegativeNumber(item, "execute_s", where);
    results.episodes.push_back(std::move(episode));
  }
  return results;
}

EvalResults ReadEvalResults(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseEvalResultsJson(text.str(), path.string());
}

void WriteEvalResults(const std::filesystem::path& path, const EvalResults& results) {
  WriteTextFileAtomically(path, EvalResultsJson(results));
}

EvalResults MergeEvalResults(const std::vector<EvalResults>& parts,
                             const std::vector<std::string>& names) {
  GOS_CHECK(parts.size() == names.size());
  EvalResults merged;
  merged.shard = "merged";
  if (parts.empty()) return merged;
  merged.model = parts[0].model;
  merged.config = parts[0].config;
  merged.checkpoint = parts[0].checkpoint;
  merged.max_steps = parts[0].max_steps;
  merged.camera_size_px = parts[0].camera_size_px;
  merged.sweep = parts[0].sweep;
  const auto sweep_text = [](const std::optional<EvalSweep>& sweep) {
    if (!sweep) return std::string("not recorded");
    std::string tasks;
    for (const std::string& task : sweep->tasks) tasks += (tasks.empty() ? "" : ",") + task;
    return "--task " + tasks + " --variant " + VariantName(sweep->variant) + " --episodes " +
           std::to_string(sweep->episodes_per_task) + " --seed " + std::to_string(sweep->seed);
  };
  std::map<std::tuple<std::string, Variant, uint64_t>, size_t> owner;
  const auto shard_of = [&](size_t i) {
    if (parts[i].shard == "merged") {
      throw InputError(names[i] + ": already a merge (eval-merge joins the shards of one sweep)");
    }
    try {
      return ParseShard(parts[i].shard);
    } catch (const InputError&) {
      throw InputError(names[i] + ": shard '" + parts[i].shard.substr(0, 40) + "' is not I/N");
    }
  };
  const Shard first_shard = shard_of(0);
  std::map<int, size_t> shard_owner;  // shard index -> part
  for (size_t i = 0; i < parts.size(); ++i) {
    const EvalResults& part = parts[i];
    if (!part.complete) {
      throw InputError(names[i] + ": an unfinished run (rerun the same gos eval to finish it)");
    }
    const auto differs = [&](const char* what, const std::string& a, const std::string& b) {
      if (a != b) {
        throw InputError(names[i] + ": " + what + " '" + b.substr(0, 300) + "' differs from " +
                         names[0] + "'s '" + a.substr(0, 300) + "'");
      }
    };
    differs("model", merged.model, part.model);
    differs("config", merged.config, part.config);
    differs("checkpoint", merged.checkpoint, part.checkpoint);
    differs("sweep", sweep_text(merged.sweep), sweep_text(part.sweep));
    differs("max_steps", std::to_string(merged.max_steps), std::to_string(part.max_steps));
    differs("camera_size_px", std::to_string(merged.camera_size_px),
            std::to_string(part.camera_size_px));
    const Shard shard = shard_of(i);
    if (shard.count != first_shard.count) {
      throw InputError(names[i] + ": shard " + part.shard + " is not one of " + names[0] + "'s " +
                       std::to_string(first_shard.count) + " shards");
    }
    if (const auto [it, added] = shard_owner.emplace(shard.index, i); !added) {
      throw InputError(names[i] + ": shard " + part.shard + " is also in " + names[it->second]);
    }
    for (const EvalEpisodeResult& episode : part.episodes) {
      try {
        FindTask(episode.task);
      } catch (const InputError& error) {
        throw InputError(names[i] + ": " + error.what());
      }
      if (episode.steps > part.max_steps) {
        throw InputError(names[i] + ": episode " + episode.task + " seed " +
                         std::to_string(episode.seed) + " took " + std::to_string(episode.steps) +
                         " steps, more than max_steps " + std::to_string(part.max_steps));
      }
      const auto key = std::make_tuple(episode.task, episode.variant, episode.seed);
      const auto [it, inserted] = owner.emplace(key, i);
      if (!inserted) {
        throw InputError(names[i] + ": episode " + episode.task + " " +
                         VariantName(episode.variant) + " seed " + std::to_string(episode.seed) +
                         " is also in " + names[it->second]);
      }
      merged.episodes.push_back(episode);
    }
  }
  if (static_cast<int>(shard_owner.size()) != first_shard.count) {
    std::string missing;
    for (int index = 0; index < first_shard.count && missing.size() < 200; ++index) {
      if (shard_owner.count(index) == 0) {
        missing += (missing.empty() ? "" : ", ") + std::to_string(index) + "/" +
                   std::to_string(first_shard.count);
      }
    }
    throw InputError("eval-merge: incomplete shard set: " + missing + " missing (" +
                     std::to_string(shard_owner.size()) + " of " +
                     std::to_string(first_shard.count) + " given)");
  }
  if (merged.sweep) {
    // Every episode of the sweep, and nothing else.
    const EvalSweep& sweep = *merged.sweep;
    size_t planned = 0;
    for (const EvalEpisodeSpec& spec :
         PlanEvalEpisodes(sweep.tasks, sweep.variant, sweep.episodes_per_task, sweep.seed)) {
      ++planned;
      if (owner.count(std::make_tuple(spec.task, spec.variant, spec.seed)) == 0) {
        throw InputError("eval-merge: episode " + spec.task + " " + VariantName(spec.variant) +
                         " seed " + std::to_string(spec.seed) + " of the sweep (" +
                         sweep_text(merged.sweep) + ") is in none of the shards");
      }
    }
    if (owner.size() != planned) {
      for (const auto& [key, part] : owner) {
        const auto& [task, variant, seed] = key;
        const bool in_sweep =
            std::find(sweep.tasks.begin(), sweep.tasks.end(), task) != sweep.tasks.end() &&
            variant == sweep.variant && seed >= sweep.seed &&
            seed - sweep.seed < static_cast<uint64_t>(sweep.episodes_per_task);
        if (!in_sweep) {
          throw InputError(names[part] + ": episode " + task + " " + VariantName(variant) +
                           " seed " + std::to_string(seed) + " is not in the sweep (" +
                           sweep_text(merged.sweep) + ")");
        }
      }
    }
  }
  SortEpisodes(&merged.episodes);
  return merged;
}

int TrainedCameraSizePx(const std::string& training_json) {
  const nlohmann::json json = nlohmann::json::parse(training_json, nullptr, false);
  if (!json.is_object() || !json.contains("camera_size_px")) return 0;
  const nlohmann::json& size = json.at("camera_size_px");
  if (!size.is_number_integer()) return 0;
  const int64_t px = size.get<int64_t>();
  return px >= 8 && px <= 4096 ? static_cast<int>(px) : 0;  // gos demos' --size range
}

int PolicyCameraSizePx(int requested_px, int trained_px) {
  if (requested_px > 0) return requested_px;
  return trained_px > 0 ? trained_px : kPolicyRenderSizePx;
}

}  // namespace gos
