// The robot flags every command that loads a URDF shares (--package-path, --touch-link,
// --fixed-base, --floating-base), and their replay from policy.json: see commands.hpp.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "commands.hpp"
#include "crawler/core/fields.hpp"
#include "crawler/io/settings_json.hpp"
#include "crawler/policy/policy.hpp"
#include "crawler/robot/plausibility.hpp"
#include "crawler/robot/robot_model.hpp"

namespace crawler::app {

namespace fs = std::filesystem;

std::string flagOf(const std::string& field) {
  std::string f = "--" + field;
  for (char& c : f)
    if (c == '_') c = '-';
  return f;
}

void addEnvFlags(CLI::App& cmd, EnvFlags& flags) {
  const env::CrawlerEnvConfig defaults;
  const std::vector<core::Field> fields = core::listFields(defaults);
  flags.flags.reserve(fields.size());  // the options keep pointers into it
  for (const core::Field& field : fields) {
    flags.flags.push_back({field.spec.name, "", nullptr});
    EnvFlags::Flag& f = flags.flags.back();
    CLI::Option* opt =
        cmd.add_option(flagOf(field.spec.name), f.value, std::string("env: ") + field.spec.help);
    opt->default_str(core::fieldText(field.value));
    if (std::holds_alternative<std::string>(field.value)) {
      opt->type_name("TEXT");
      if (!field.spec.choices.empty()) opt->check(CLI::IsMember(field.spec.choices));
    } else {
      opt->type_name(std::holds_alternative<int>(field.value) ? "INT" : "FLOAT");
      opt->transform(fieldInRange(field.spec, std::holds_alternative<int>(field.value)));
    }
    f.option = opt;
  }
  cmd.add_option("--target", flags.target,
                 "env: reward reach's target X,Y,Z in world [m] (sets --reach-x, --reach-y, "
                 "--reach-z)")
      ->type_name("X,Y,Z");
}

env::CrawlerEnvConfig envConfigFrom(const EnvFlags& flags) {
  env::CrawlerEnvConfig c;
  for (const EnvFlags::Flag& f : flags.flags) {
    if (f.option->count() == 0 && f.value.empty()) continue;
    try {
      core::assignFieldText(c, f.name, f.value);
    } catch (const std::invalid_argument& e) {
      throw InputError(flagOf(f.name) + ": " + e.what());
    }
  }
  if (!flags.target.empty()) {
    const std::string& t = flags.target;
    const auto a = t.find(','), b = a == std::string::npos ? a : t.find(',', a + 1);
    if (b == std::string::npos || t.find(',', b + 1) != std::string::npos)
      throw InputError("--target: expected X,Y,Z (three numbers), got '" + t + "'");
    const std::string parts[3] = {t.substr(0, a), t.substr(a + 1, b - a - 1), t.substr(b + 1)};
    const char* names[3] = {"reach_x", "reach_y", "reach_z"};
    double* fields[3] = {&c.reach_x, &c.reach_y, &c.reach_z};
    for (int k = 0; k < 3; ++k) {
      const double given = *fields[k];  // a --reach-x etc. that was given (options.toml has both)
      bool flag = false;
      for (const EnvFlags::Flag& f : flags.flags)
        flag = flag || (f.name == names[k] && !f.value.empty());
      try {
        core::assignFieldText(c, names[k], parts[k]);
      } catch (const std::invalid_argument& e) {
        throw InputError("--target: " + std::string(e.what()));
      }
      if (flag && given != *fields[k])
        throw InputError("--target " + t + " contradicts " + flagOf(names[k]) + " " +
                         core::fieldText(given));
    }
  }
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  // options.toml: the effective value of every field
  for (const core::Field& field : core::listFields(c))
    for (const EnvFlags::Flag& f : flags.flags)
      if (f.name == field.spec.name && f.option->count() == 0)
        f.option->default_str(core::fieldText(field.value));
  return c;
}

void addRobotFlags(CLI::App& cmd, RobotFlags& f) {
  cmd.add_option("--package-path", f.package_paths,
                 "folder searched for package://NAME/... meshes (repeatable; searched before "
                 "CRAWLER_PACKAGE_PATH, colon-separated)")
      ->type_name("DIR");
  cmd.add_option("--touch-link", f.touch_links,
                 "add a contact sensor on this URDF link without editing the file (repeatable; "
                 "a merged frame counts as the link it was merged into)")
      ->type_name("LINK");
  cmd.add_flag("--fixed-base", f.fixed_base,
               "fix the robot's root link to the world (automatic for a `world` "
               "root or a mass-0 root)");
  cmd.add_flag("--floating-base", f.floating_base,
               "let the root move freely even when the URDF fixes it (a mass-0 "
               "root then gets a small default mass)");
  // (checked in robotSpec, not by CLI11: options.toml writes both flags, false)
}

io::RobotSpec robotSpec(const RobotFlags& f) {
  if (f.fixed_base && f.floating_base)
    throw InputError("--fixed-base and --floating-base exclude each other");
  io::RobotSpec spec;
  for (const std::string& p : f.package_paths)
    spec.package_paths.push_back(fs::absolute(p).lexically_normal().string());
  spec.touch_links = f.touch_links;
  if (f.fixed_base) spec.fixed_base = true;
  if (f.floating_base) spec.fixed_base = false;
  return spec;
}

namespace {

std::string list(const std::vector<std::string>& v) {
  std::string out = "[";
  for (std::size_t k = 0; k < v.size(); ++k) out += (k ? ", " : "") + v[k];
  return out + "]";
}

std::string base(const std::optional<bool>& b) {
  return !b ? "from the URDF" : *b ? "--fixed-base" : "--floating-base";
}

}  // namespace

io::RobotSpec replaySpec(const RobotFlags& f, const PolicyFile& pf,
                         const std::string& policy_path) {
  const io::RobotSpec given = robotSpec(f);
  if (!pf.robot) return given;  // a policy file from before robot specs: the flags alone
  io::RobotSpec spec = *pf.robot;
  // a flag may repeat what the policy was trained with, never contradict it
  if (!f.touch_links.empty() && given.touch_links != spec.touch_links)
    throw InputError(policy_path + ": trained with touch links " + list(spec.touch_links) +
                     ", the command gives --touch-link " + list(given.touch_links) +
                     ": a policy sees its sensors; drop the flag");
  if ((f.fixed_base || f.floating_base) && given.fixed_base != spec.fixed_base)
    throw InputError(policy_path + ": trained with the base " + base(spec.fixed_base) +
                     ", the command gives " + base(given.fixed_base) + ": drop the flag");
  // package paths only say where meshes are: the command's come first
  if (!given.package_paths.empty()) {
    std::vector<std::string> paths = given.package_paths;
    for (const auto& p : spec.package_paths) paths.push_back(p);
    spec.package_paths = paths;
  }
  return spec;
}

std::shared_ptr<const robot::RobotModel> loadRobot(const std::string& urdf,
                                                   const io::RobotSpec& spec) {
  return std::make_shared<const robot::RobotModel>(
      robot::loadUrdfFile(urdf, io::loadOptionsOf(spec)));
}

env::CrawlerEnvConfig replayEnvConfig(const PolicyFile& pf, const std::string& policy_path) {
  env::CrawlerEnvConfig config;
  if (!pf.env_config) return config;  // a policy file from before env specs: the defaults
  try {
    io::fieldsFromJson(policy_path + ": \"env_config\"", *pf.env_config, config);
    config.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  return config;
}

void addPolicyClassFlag(CLI::App& cmd, std::string& name) {
  std::vector<std::string> names;
  for (const policy::PolicyClass* c : policy::policyClasses()) names.emplace_back(c->name());
  cmd.add_option("--policy-class", name,
                 "policy class: sigmoid-gaussian (the paper's; (2S+1) J parameters) or "
                 "periodic-gaussian (gait-shaped: per joint a two-harmonic cycle on a shared "
                 "frequency plus touch feedback; (6+T) J + 1 parameters; action noise sigma >= "
                 "0.1) or periodic-gaussian-fine (the same with sigma in (0.03, 0.08))")
      ->check(CLI::IsMember(names))
      ->capture_default_str();
}

const policy::PolicyClass& policyClassOf(const std::string& name) {
  try {
    return policy::findPolicyClass(name);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--policy-class: ") + e.what());
  }
}

void warnAboutRobot(const robot::RobotModel& model) {
  if (!model.notes().empty())
    std::fprintf(stderr,
                 "crawler: note: %s: loaded with %zu adjustment%s (massless frames merged, "
                 "defaults, fixed base): `crawler inspect` lists them\n",
                 model.source().c_str(), model.notes().size(),
                 model.notes().size() == 1 ? "" : "s");
  if (model.touchSensors().empty())
    std::fprintf(stderr,
                 "crawler: warning: %s: no touch sensor (T = 0): the policy sees joint angles "
                 "only; add one with --touch-link LINK\n",
                 model.source().c_str());
  // implausible masses, inertias and efforts: the first few, then how many more (pybullet's
  // robots carry placeholder inertias on most links: 26 lines would bury the output)
  const std::vector<std::string> implausible = robot::plausibilityWarnings(model);
  constexpr std::size_t kShown = 3;
  for (std::size_t k = 0; k < std::min(kShown, implausible.size()); ++k)
    std::fprintf(stderr, "crawler: warning: %s: %s\n", model.source().c_str(),
                 implausible[k].c_str());
  if (implausible.size() > kShown)
    std::fprintf(stderr,
                 "crawler: warning: %s: %zu more plausibility warnings: `crawler inspect %s` "
                 "lists them\n",
                 model.source().c_str(), implausible.size() - kShown, model.source().c_str());
}

}  // namespace crawler::app
