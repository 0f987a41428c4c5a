// How well a checkpoint fits its own training samples, offline: each observation of the given
// episodes is built exactly as training builds it (no augmentation), run through Infer, and its
// predicted action compared with the label. Separates "the network does not fit its data" from
// "closed-loop inputs differ from the training samples" (compare with gos diagnose's step 0 on
// the same seeds):
//   training_fit CKPT EPISODE_DIR...
// One line per sample (task, seed, observation, keyframe, translation error mm, rotation error
// deg, gripper agreement), then the median translation error per task.
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include "base/bench_support.h"
#include "base/error.h"
#include "engine/held_joint_path.h"
#include "policy/checkpoint.h"
#include "policy/training_data.h"
#include "scenes/dataset.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: training_fit CKPT EPISODE_DIR...\n");
    return 2;
  }
  try {
    const gos::LoadedCheckpoint loaded = gos::LoadCheckpoint(argv[1]);
    const gos::Policy& policy = loaded.policy;
    const gos::SampleOptions options = gos::SampleOptionsFor(policy.variant(), policy.config());
    std::map<std::string, std::vector<double>> errors_mm;  // task -> start-sample errors
    std::map<std::string, std::vector<double>> all_mm;
    for (int a = 2; a < argc; ++a) {
      const gos::DemoEpisode episode = gos::DatasetReader::LoadEpisode(argv[a]);
      for (const gos::ObservationPair& pair : gos::PairObservationsWithKeyframes(episode)) {
        const gos::DemoObservation observation =
            gos::DatasetReader::LoadObservation(episode, pair.observation);
        const gos::TrainingSample sample =
            gos::MakeTrainingSample(episode, observation, pair, options);
        const gos::PolicyOutput output = policy.Infer({sample.input});
        const gos::PolicyAction& action = output.samples[0].action;
        const double error_mm = (action.target_W - sample.target.target_W).norm() * 1000;
        const Eigen::Quaterniond q(action.quaternion_xyzw[3], action.quaternion_xyzw[0],
                                   action.quaternion_xyzw[1], action.quaternion_xyzw[2]);
        const double rotation_deg =
            gos::GripperSymmetricAngle(q.toRotationMatrix(),
                                       sample.target.rotation_W.toRotationMatrix()) *
            180 / M_PI;
        std::printf("%s seed %llu obs %d keyframe %d: %.1f mm, %.1f deg, gripper %s\n",
                    episode.task.c_str(), static_cast<unsigned long long>(episode.seed),
                    pair.observation, pair.keyframe, error_mm, rotation_deg,
                    action.gripper_open == sample.target.gripper_open ? "agrees" : "differs");
        if (pair.observation == 0) errors_mm[episode.task].push_back(error_mm);
        all_mm[episode.task].push_back(error_mm);
      }
    }
    for (const auto& [task, errors] : all_mm) {
      const std::vector<double>& start = errors_mm[task];
      std::printf("%s: median translation error %.1f mm over %zu samples, %.1f mm at the start\n",
                  task.c_str(), gos::Median(errors), errors.size(),
                  start.empty() ? NAN : gos::Median(start));
    }
  } catch (const gos::InputError& error) {
    std::fprintf(stderr, "training_fit: %s\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "training_fit: %s\n", error.what());
    return 1;
  }
  return 0;
}
