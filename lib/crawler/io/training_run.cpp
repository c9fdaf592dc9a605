#include "crawler/io/training_run.hpp"

#include <optional>
#include <utility>

#include "crawler/io/settings_json.hpp"
#include "crawler/learn/checkpoint.hpp"
#include "crawler/learn/curve.hpp"
#include "crawler/learn/fault_rule.hpp"

namespace crawler::io {

namespace fs = std::filesystem;

std::string RunNames::of(const std::string& key) const {
  if (name) return name(key);
  if (key == "robot") return "flags (--package-path, --touch-link, --fixed-base, --floating-base)";
  std::string flag = "--" + key;  // the program's flags: --eval-every, --package-path
  for (char& c : flag)
    if (c == '_') c = '-';
  return flag;
}

namespace {

// "--population 30 in the checkpoint, 40 now; --seed 0 in the checkpoint, 1 now"
std::string differences(const learn::Learner& saved, const learn::LearnerConfig& now,
                        std::uint64_t seed, const RunNames& names) {
  const std::pair<const char*, const char*> keys[] = {{"/method", "method"},
                                                      {"/eval/every", "eval_every"},
                                                      {"/eval/episodes", "eval_episodes"},
                                                      {"/eval/episode_steps", "eval_steps"}};
  std::string out;
  auto add = [&](const std::string& key, const std::string& then, const std::string& given) {
    out += (out.empty() ? "" : "; ") + names.of(key) + " " + then + " in the checkpoint, " + given +
           " now";
  };
  for (const ConfigDifference& d : configDifferences(saved.config(), now)) {
    std::string key = d.pointer;
    const std::string prefix = "/settings/";
    if (d.pointer.compare(0, prefix.size(), prefix) == 0) key = d.pointer.substr(prefix.size());
    for (const auto& [pointer, name] : keys)
      if (d.pointer == pointer) key = name;
    add(key, d.a, d.b);
  }
  if (saved.seed() != seed) add("seed", std::to_string(saved.seed()), std::to_string(seed));
  return out;
}

// The policy file a resumed run wrote must name what is asked now.
void checkSubject(const fs::path& policy_json, const RunSubject& now, const RunNames& names) {
  PolicyFile prev;
  try {
    prev = loadPolicyFile(policy_json.string());
  } catch (const PolicyFileError& e) {
    throw TrainingRunError(e.what());
  }
  const std::string prev_urdf = prev.urdf.empty() ? now.urdf : prev.urdf;
  const bool same = now.toy() ? prev_urdf == now.urdf
                              : fs::absolute(prev_urdf).lexically_normal().string() == now.urdf;
  if (!same)
    throw TrainingRunError((policy_json.parent_path() / TrainingRun::kCheckpoint).string() +
                           ": the run was trained on " + prev_urdf + ", not " + now.urdf);
  if (now.toy()) return;
  if (prev.robot && now.robot && !(*prev.robot == *now.robot))
    throw TrainingRunError(policy_json.string() + ": the run loaded its robot with other " +
                           names.of("robot") + ": " + names.again);
  if (prev.env_config && now.env_config)
    for (const auto& [key, value] : now.env_config->items()) {
      const bool recorded = prev.env_config->contains(key);
      if (!recorded && now.env_defaults && now.env_defaults->contains(key) &&
          (*now.env_defaults)[key] == value)
        continue;  // a setting newer than the run, at its default: what the run had
      if (!recorded || (*prev.env_config)[key] != value)
        throw TrainingRunError(policy_json.string() + ": the run was trained with " +
                               names.of(key) + " " +
                               (prev.env_config->contains(key) ? (*prev.env_config)[key].dump()
                                                               : std::string("(not recorded)")) +
                               ", not " + value.dump() + ": " + names.again);
    }
}

// " or a smaller --population / --episode-steps"
std::string smallerFirstIteration(const learn::LearnerConfig& c, const RunNames& names) {
  std::string keys;
  for (const core::Field& s : core::listFields(c.settings()))
    for (const char* key : {"population", "episodes", "episode_steps"})
      if (std::string(s.spec.name) == key) keys += (keys.empty() ? "" : " / ") + names.of(key);
  return keys.empty() ? std::string() : " or a smaller " + keys;
}

}  // namespace

TrainingRun::TrainingRun(fs::path dir, std::unique_ptr<learn::Learner> learner, RunSubject subject)
    : dir_(std::move(dir)), learner_(std::move(learner)), subject_(std::move(subject)) {}

void TrainingRun::checkBudget(const learn::LearnerConfig& config, std::uint64_t budget,
                              const RunNames& names) {
  if (learn::firstIterationSteps(config) > budget)
    throw TrainingRunError(names.of("steps") + " " + std::to_string(budget) + " does not cover " +
                           learn::describeFirstIteration(config) + ": give " + names.of("steps") +
                           " >= " + std::to_string(learn::firstIterationSteps(config)) +
                           smallerFirstIteration(config, names));
}

TrainingRun TrainingRun::start(fs::path dir, const learn::LearnerConfig& config,
                               const policy::PolicyShape& shape, std::uint64_t seed,
                               std::uint64_t budget, RunSubject subject, const RunNames& names) {
  checkBudget(config, budget, names);
  return TrainingRun(std::move(dir), learn::makeLearner(config, shape, seed, budget), std::move(subject));
}

TrainingRun TrainingRun::resume(fs::path dir, const learn::LearnerConfig& config,
                                const policy::PolicyShape& shape, std::uint64_t seed,
                                std::uint64_t budget, RunSubject subject, const RunNames& names) {
  const fs::path ckpt = dir / kCheckpoint;
  if (!fs::exists(ckpt)) throw TrainingRunError(ckpt.string() + ": no checkpoint to resume");
  std::unique_ptr<learn::Learner> learner;
  try {
    learner = learn::Learner::load(ckpt.string());
  } catch (const learn::CheckpointError& e) {
    throw TrainingRunError(e.what());
  }
  if (!(learner->shape() == shape))
    throw TrainingRunError(ckpt.string() + ": the checkpoint's policy has S = " +
                           std::to_string(learner->shape().observation_size) +
                           ", J = " + std::to_string(learner->shape().action_size) +
                           ", this robot S = " + std::to_string(shape.observation_size) +
                           ", J = " + std::to_string(shape.action_size));
  if (!learn::sameConfig(learner->config(), config) || learner->seed() != seed)
    throw TrainingRunError(ckpt.string() + ": the run was made with other settings (" +
                           differences(*learner, config, seed, names) + "); " + names.again);
  if (learner->envSteps() > budget)
    throw TrainingRunError(names.of("steps") + " " + std::to_string(budget) + " is less than the " +
                           std::to_string(learner->envSteps()) + " env steps " + dir.string() +
                           " has already trained: a run cannot be shortened (give " +
                           names.of("steps") + " >= " + std::to_string(learner->envSteps()) + ")");
  if (fs::exists(dir / kPolicy)) checkSubject(dir / kPolicy, subject, names);
  return TrainingRun(std::move(dir), std::move(learner), std::move(subject));
}

TrainingRun TrainingRun::adopt(fs::path dir, std::unique_ptr<learn::Learner> learner,
                               RunSubject subject) {
  return TrainingRun(std::move(dir), std::move(learner), std::move(subject));
}

bool TrainingRun::finished(std::uint64_t budget) const {
  const learn::Learner& l = *learner_;
  return !l.nextIterationFits(budget) && !l.records().empty() &&
         l.records().back().env_steps == l.envSteps();
}

void TrainingRun::save() const {
  if (dir_.empty()) return;
  learner_->save(checkpointPath().string());
  learn::writeCurveCsvFile(curvePath().string(), learner_->records(), learner_->method());
  PolicyFile pf = policyFileOf(*learner_, subject_.urdf, subject_.env_description);
  pf.robot = subject_.robot;
  pf.env_config = subject_.env_config;
  writePolicyFile(policyPath(), pf, learner_.get());
}

TrainingRun::End TrainingRun::run(learn::EnvPool& pool, std::uint64_t budget,
                                  const learn::RecordSink& on_record, const Progress& progress) {
  bool faulted = false;
  // the iteration the last save() was at: the final record is saved as it arrives, and not
  // again when the run ends right after it (an archive run's checkpoint is megabytes); a record
  // comes only between iterations, so the iteration count says whether anything is unsaved
  std::optional<std::uint64_t> saved;
  const bool finished = learner_->run(
      pool, budget,
      [&](const learn::Record& r) {
        save();
        saved = learner_->iterations();
        if (on_record) on_record(r);
      },
      [&] {
        faulted = learn::learnerMostFaulted(*learner_);
        if (faulted) return false;
        return progress ? progress(*learner_) : true;
      });
  if (saved != learner_->iterations()) save();
  if (finished) return End::Budget;
  return faulted ? End::Faults : End::Stopped;
}

std::string TrainingRun::faultMessage(const std::string& last_fault) const {
  return learn::faultMessage(subject_.urdf, learner_->faultedEpisodes(), learner_->episodes(),
                             "training episodes", last_fault) +
         (dir_.empty() ? std::string() : "; the run so far is in " + dir_.string());
}

}  // namespace crawler::io
