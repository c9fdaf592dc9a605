// The `crawler` program: the subcommands (cmd_<name>.cpp), the options file (--options, CLI11's
// TOML-style config) and the exit codes: 0 ok, 2 bad input or usage, 1 internal failure. Every
// error is one line on stderr.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "crawler/core/input_file.hpp"
#include "crawler/core/number_text.hpp"
#include "crawler/learn/fault_rule.hpp"
#include "crawler/core/output_file.hpp"
#include "policy_file.hpp"
#include "crawler/robot/robot_model.hpp"

#ifndef CRAWLER_VERSION
#define CRAWLER_VERSION "unknown"
#endif

namespace crawler::app {

namespace {

// core/number_text's message names the key; CLI11 puts the option's name in front of ours.
constexpr const char* kValue = "value";

}  // namespace

CLI::Validator wholeInRange(std::int64_t lo, std::int64_t hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        try {
          text = std::to_string(core::wholeFromText(kValue, text, lo, hi));
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
        return {};
      },
      "INT in [" + std::to_string(lo) + " - " + std::to_string(hi) + "]");
}

CLI::Validator realInRange(double lo, double hi) {
  char desc[96];
  std::snprintf(desc, sizeof desc, "NUMBER in [%.15g - %.15g]", lo, hi);
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        try {
          text = core::shortestText(core::realFromText(kValue, text, lo, hi));
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
        return {};
      },
      desc);
}

CLI::Validator fieldInRange(const core::FieldSpec& spec, bool integer) {
  core::FieldSpec as_value = spec;  // the message names "value": CLI11 names the flag
  as_value.name = kValue;
  return CLI::Validator(
      [as_value, integer](std::string& text) -> std::string {
        try {
          const core::FieldValue v =
              core::fieldNumber(as_value, integer, core::numberFromText(kValue, text));
          text = integer ? std::to_string(std::get<int>(v))
                         : core::shortestText(std::get<double>(v));
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
        return {};
      },
      (integer ? "INT in " : "NUMBER in ") + core::rangeText(spec.min, spec.max));
}

CLI::Validator unsignedInteger() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        try {
          text = std::to_string(core::unsignedFromText(kValue, text));
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
        return {};
      },
      "UINT");
}

namespace {

std::string g_command_line;
// True from the moment CLI11 starts reading the options file until its values are all applied
// (the --options option's own callback, which CLI11 runs before any command-line value is
// converted): an error thrown meanwhile is the file's.
bool g_reading_options_file = false;
// The options file's keys and their lines ("train.steps" -> 3), for messages naming the line.
std::map<std::string, int> g_options_lines;

class OptionsFileFormat : public CLI::ConfigTOML {
 public:
  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override {
    g_reading_options_file = true;
    return CLI::ConfigTOML::from_config(input);
  }
};

std::string shellQuote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-+=./:,@%") == std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

enum class Kind { Flag, Integer, Unsigned, Float, Text, List };

struct OptionValue {
  std::string name;
  Kind kind = Kind::Text;
  std::vector<std::string> values;  // one for every kind but List; none = not set
};

bool startsWith(const std::string& s, const char* prefix) {
  return s.rfind(prefix, 0) == 0;
}

// Options that name a file or folder. Their values are recorded as absolute paths, so that an
// options.toml repeats its run from any folder.
bool isPathOption(const std::string& name) {
  for (const char* p : {"urdf", "policy", "gait", "out", "gif", "config", "ceiling", "package-path"})
    if (name == p) return true;
  return false;
}

std::string absolutePath(const std::string& p) {
  if (p.empty()) return p;
  std::error_code ec;
  const std::filesystem::path a = std::filesystem::absolute(p, ec);
  return ec ? p : a.lexically_normal().string();
}

std::vector<OptionValue> effectiveOptions(const CLI::App& cmd) {
  std::vector<OptionValue> out;
  for (const CLI::Option* opt : cmd.get_options()) {
    if (!opt->get_configurable()) continue;  // --help, --options
    OptionValue v;
    v.name = opt->get_single_name();
    if (v.name.empty()) continue;
    if (opt->get_expected_min() == 0 && opt->get_type_size_max() <= 1) {
      // A flag: true when it is in effect, the way an options file says it (`no-labels = true`
      // means --no-labels was given, whatever variable it clears).
      v.kind = Kind::Flag;
      bool in_effect = false;  // not given: off
      if (opt->count() > 0) {
        try {
          // The stored result is the variable's value; `on` is what giving the flag stores.
          const bool value = CLI::detail::to_flag_value(opt->results().back()) > 0;
          const bool on = CLI::detail::to_flag_value(opt->get_flag_value(v.name, "true")) > 0;
          in_effect = value == on;
        } catch (const std::exception&) {
        }
      }
      v.values = {in_effect ? "true" : "false"};
    } else if (opt->get_items_expected_max() > 1) {
      v.kind = Kind::List;
      if (opt->count() > 0) v.values = opt->reduced_results();
    } else {
      const std::string type = opt->get_type_name();
      v.kind = startsWith(type, "UINT")    ? Kind::Unsigned
               : startsWith(type, "INT")   ? Kind::Integer
               : startsWith(type, "FLOAT") ? Kind::Float
                                           : Kind::Text;
      std::string value;
      if (opt->count() > 0) {
        const auto r = opt->reduced_results();
        if (!r.empty()) value = r.back();
      } else {
        value = opt->get_default_str();
      }
      if (!value.empty()) v.values = {value};
    }
    if (isPathOption(v.name) && v.kind != Kind::Flag)
      for (std::string& s : v.values) s = absolutePath(s);
    out.push_back(std::move(v));
  }
  return out;
}

bool hasSubcommand(const CLI::App& app, const std::string& name) {
  for (const CLI::App* sub : app.get_subcommands({}))
    if (sub->get_name() == name) return true;
  return false;
}

std::string tomlString(const std::string& s) {
  // CLI11's reader strips one pair of quotes and knows no escapes.
  return s.find('"') == std::string::npos ? "\"" + s + "\"" : "'" + s + "'";
}

// What CLI11's TOML-style reader takes silently or blames on the wrong thing: a section given
// twice (it keeps one), an option given twice in a section, a string without its closing quote
// (it keeps the quote in the value, and the error then names a file called `"robots/...`).
// Returns "line N: problem", or "" when the file is fine for CLI11 to read.
std::string lintOptionsFile(const std::string& text) {
  std::map<std::string, int> sections;
  std::map<std::string, int>& keys = g_options_lines;  // "section.key" -> line
  keys.clear();
  std::string section;
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#' || line[first] == ';') continue;
    line = line.substr(first);
    while (!line.empty() && (line.back() == ' ' || line.back() == '\t' || line.back() == '\r'))
      line.pop_back();
    const std::string at = "line " + std::to_string(n) + ": ";
    if (line.front() == '[') {
      const auto close = line.find(']');
      if (close == std::string::npos) return at + "a section header without its closing ']'";
      section = line.substr(1, close - 1);
      const auto [it, fresh] = sections.emplace(section, n);
      if (!fresh)
        return at + "section [" + section + "] given twice (first at line " +
               std::to_string(it->second) + "): merge them";
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;  // CLI11 reports it
    std::string key = line.substr(0, eq);
    while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.pop_back();
    const auto [it, fresh] = keys.emplace(section + "." + key, n);
    if (!fresh)
      return at + "'" + key + "' given twice in [" + section + "] (first at line " +
             std::to_string(it->second) + ")";
    // every quote opened in the value is closed on the same line (before a trailing comment)
    const std::string value = line.substr(eq + 1);
    char open = 0;
    for (char c : value) {
      if (open) {
        if (c == open) open = 0;
      } else if (c == '"' || c == '\'') {
        open = c;
      } else if (c == '#') {
        break;
      }
    }
    if (open)
      return at + "the value of '" + key + "' opens a string with " + std::string(1, open) +
             " that is not closed on its line";
  }
  return {};
}

// "line N: " of option `key` (without dashes) in the options file, "" when it is not there.
std::string optionsLine(const std::string& key) {
  for (const auto& [name, line] : g_options_lines)
    if (name.size() > key.size() && name.compare(name.size() - key.size(), key.size(), key) == 0 &&
        name[name.size() - key.size() - 1] == '.')
      return "line " + std::to_string(line) + ": ";
  return {};
}

}  // namespace

const char* programVersion() {
  return CRAWLER_VERSION;
}
const std::string& commandLine() {
  return g_command_line;
}

std::string optionsToml(const CLI::App& cmd) {
  const std::string name = cmd.get_name();
  std::string t = "# crawler " + name +
                  ": the effective value of every option (command line, else options file, "
                  "else default)\n# version " +
                  programVersion() + "\n# command " + commandLine() +
                  "\n# repeat: crawler --options THIS_FILE " + name +
                  " [--out OTHER_FOLDER] (flags given there override this file)\n[" + name + "]\n";
  for (const OptionValue& v : effectiveOptions(cmd)) {
    if (v.values.empty()) {
      t += "# " + v.name + " = (not set)\n";
      continue;
    }
    std::string value;
    if (v.kind == Kind::List) {
      for (const std::string& s : v.values) value += (value.empty() ? "" : ", ") + tomlString(s);
      value = "[" + value + "]";
    } else if (v.kind == Kind::Text) {
      value = tomlString(v.values.front());
    } else {
      value = v.values.front();
    }
    t += v.name + " = " + value + "\n";
  }
  return t;
}

nlohmann::json optionsJson(const CLI::App& cmd) {
  nlohmann::json j = nlohmann::json::object();
  for (const OptionValue& v : effectiveOptions(cmd)) {
    if (v.kind == Kind::List) {
      j[v.name] = v.values;
      continue;
    }
    if (v.values.empty()) {
      j[v.name] = nullptr;
      continue;
    }
    const std::string& s = v.values.front();
    char* end = nullptr;
    switch (v.kind) {
      case Kind::Flag:
        j[v.name] = s == "true";
        break;
      case Kind::Unsigned: {  // canonical decimal (the numeric transforms rewrote it)
        const unsigned long long u = std::strtoull(s.c_str(), &end, 10);
        j[v.name] = *end == '\0' ? nlohmann::json(u) : nlohmann::json(s);
        break;
      }
      case Kind::Integer: {
        const long long i = std::strtoll(s.c_str(), &end, 10);
        j[v.name] = *end == '\0' ? nlohmann::json(i) : nlohmann::json(s);
        break;
      }
      case Kind::Float: {
        const double d = std::strtod(s.c_str(), &end);
        j[v.name] = *end == '\0' ? nlohmann::json(d) : nlohmann::json(s);
        break;
      }
      default:
        j[v.name] = s;
    }
  }
  return j;
}

void writeOptionsFile(const std::filesystem::path& dir, const CLI::App& cmd) {
  writeTextAtomic(dir / "options.toml", optionsToml(cmd));
}

}  // namespace crawler::app

int main(int argc, char** argv) {
  using namespace crawler::app;
  for (int i = 0; i < argc; ++i)
    g_command_line += (i ? " " : "") + (i ? shellQuote(argv[i]) : std::string("crawler"));

  CLI::App app{"crawler: learn a gait for a URDF robot in Bullet with GA + importance sampling"};
  // Inherited by the subcommands added below.
  app.option_defaults()->always_capture_default();
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.config_formatter(std::make_shared<OptionsFileFormat>());
  app.fallthrough();  // --options is also accepted after the subcommand's name
  CLI::Option* options_file = app.set_config(
      "--options", "",
      "read options from a TOML file: a [SUBCOMMAND] section of `long-option = value` lines "
      "(e.g. [train] steps = 30000); flags on the command line override the file. Every run "
      "folder gets an options.toml that repeats the run.");
  options_file->type_name("FILE")->each([](const std::string&) { g_reading_options_file = false; });
  app.set_version_flag("--version", programVersion());
  app.require_subcommand(1);
  addInspectCommand(app);
  addGaitCommand(app);
  addTrainCommand(app);
  addEvalCommand(app);
  addExperimentCommand(app);
  addRenderCommand(app);
  addSearchCommand(app);
  for (CLI::App* sub : app.get_subcommands({})) {
    sub->footer("Every option can also come from a file: crawler --options FILE.toml " +
                sub->get_name() + " ..., FILE.toml holding a [" + sub->get_name() +
                "] section of `long-option = value` lines; the command line overrides it.");
    // No default worth showing or writing to options.toml: a required option's, and one its
    // own check refuses (experiment's --trials 0 = keep the preset's).
    for (CLI::Option* opt : sub->get_options()) {
      // A file or folder named "" is a mistake, not "none" (`--gif ""` was silently no GIF);
      // a path options.toml cannot write back (CLI11's reader knows no escapes: a line break,
      // or both quote kinds) would make a run that cannot be repeated.
      const std::string name = opt->get_single_name();
      if (isPathOption(name))
        opt->check(CLI::Validator(
            [](std::string& v) -> std::string {
              if (v.empty()) return "an empty file name";
              if (v.find_first_of("\n\r") != std::string::npos ||
                  (v.find('"') != std::string::npos && v.find('\'') != std::string::npos))
                return "a path with a line break or both quote kinds (' and \") cannot be "
                       "recorded in options.toml: rename it";
              return {};
            },
            ""));
      if (opt->get_required()) opt->default_str("");
      for (int k = 0; !opt->get_default_str().empty(); ++k) {
        CLI::Validator* check = nullptr;
        try {
          check = opt->get_validator(k);
        } catch (const CLI::OptionNotFound&) {
          break;
        }
        std::string value = opt->get_default_str();
        if (!(*check)(value).empty()) opt->default_str("");
      }
    }
  }

  // The options file is checked before CLI11 opens it: a regular file of at most 1 MiB (CLI11
  // would read /dev/zero for ever and block on a FIFO).
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    std::string file;
    const bool given = (a == "--options" && i + 1 < argc) || startsWith(a, "--options=");
    if (a == "--options" && i + 1 < argc) file = argv[i + 1];
    if (startsWith(a, "--options=")) file = a.substr(10);
    if (!given) continue;
    if (file.empty()) {  // CLI11 would read no file at all, silently
      std::fprintf(stderr, "crawler: error: --options: an empty file name\n");
      return 2;
    }
    std::string text;
    try {
      text = crawler::core::readInputFile(file, 1u << 20);  // then CLI11 reads it again
    } catch (const crawler::core::InputFileError& e) {
      std::fprintf(stderr, "crawler: error: %s: cannot read the options file: %s\n", oneLine(file).c_str(), e.what());
      return 2;
    }
    const std::string problem = lintOptionsFile(text);
    if (!problem.empty()) {
      std::fprintf(stderr, "crawler: error: %s: %s\n", oneLine(file).c_str(), oneLine(problem).c_str());
      return 2;
    }
  }

  try {
    // the output folder's manifest says "complete" when the command ended under its own control
    // (a result or a reported error), not when it was killed
    struct Completed {
      ~Completed() { completeOutputFolder(); }
    } completed;
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version: stdout, exit 0
    std::string msg = oneLine(e.what());
    std::string file;
    for (const std::string& f : options_file->results()) file += (file.empty() ? "" : ", ") + f;
    if (dynamic_cast<const CLI::FileError*>(&e) && !file.empty()) {
      msg = file + ": cannot read the options file (missing, or not a file)";
    } else if (g_reading_options_file && !file.empty()) {
      const std::string extras = "INI was not able to parse ";
      const std::string not_settable = "This option is not allowed in a configuration file";
      if (msg.find(not_settable) != std::string::npos) {
        // "train.resume: This option ..." -> the flag name
        std::string key = msg.substr(0, msg.find(':'));
        key = key.substr(key.find('.') + 1);
        msg = file + ": " + optionsLine(key) + "'" + key + "' cannot be set in an options file (it is an action, not a " +
              "setting of the run): give --" + key + " on the command line";
      } else if (dynamic_cast<const CLI::ConfigError*>(&e) && startsWith(msg, extras.c_str())) {
        const std::string key = msg.substr(extras.size());
        const auto dot = key.find('.');
        if (dot == std::string::npos)
          msg = file + ": '" + key + "' is outside a [SUBCOMMAND] section (e.g. [train])";
        else if (!hasSubcommand(app, key.substr(0, dot)))
          msg = file + ": unknown section [" + key.substr(0, dot) + "] (sections are subcommands)";
        else
          msg = file + ": " + optionsLine(key.substr(dot + 1)) + "unknown option '" +
                key.substr(dot + 1) + "' in section [" + key.substr(0, dot) + "]";
      } else {
        // "--steps: value must be ..." -> "FILE: line 3: --steps: value must be ..."
        std::string key = startsWith(msg, "--") ? msg.substr(2, msg.find(':') - 2) : std::string();
        msg = file + ": " + (key.empty() ? std::string() : optionsLine(key)) + msg;
      }
    } else {
      // CLI11 checks required options before leftover arguments: name the leftover first.
      const std::vector<std::string> rest = app.remaining(true);
      if (dynamic_cast<const CLI::RequiredError*>(&e) && !rest.empty()) {
        if (app.get_subcommands().empty() && !rest.front().empty() && rest.front()[0] != '-') {
          std::string known;
          for (const CLI::App* sub : app.get_subcommands({}))
            known += (known.empty() ? "" : ", ") + sub->get_name();
          msg = "unknown subcommand '" + rest.front() + "' (known: " + known + ")";
        } else {
          msg = "unknown argument '" + rest.front() + "'";
        }
      }
      const auto subs = app.get_subcommands();
      msg += "; see 'crawler" + (subs.empty() ? std::string() : " " + subs.front()->get_name()) +
             " --help'";
    }
    std::fprintf(stderr, "crawler: error: %s\n", msg.c_str());
    return 2;
  } catch (const Interrupted& e) {
    std::fprintf(stderr, "crawler: %s\n", oneLine(e.what()).c_str());
    return 128 + e.signal();
  } catch (const crawler::robot::UrdfError& e) {
    for (const std::string& problem : e.problems())  // every problem of the file, one line each
      std::fprintf(stderr, "crawler: error: %s\n", oneLine(problem).c_str());
    return 2;
  } catch (const InputError& e) {
    std::fprintf(stderr, "crawler: error: %s\n", oneLine(e.what()).c_str());
    return 2;
  } catch (const crawler::learn::PhysicsFault& e) {  // the robot, as the fault rule judged it
    std::fprintf(stderr, "crawler: error: %s\n", oneLine(e.what()).c_str());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "crawler: error: %s\n", oneLine(e.what()).c_str());
    return 2;
  } catch (const crawler::core::OutputFileError& e) {
    // The disk, not the program: full, over quota, read-only (exit 1, the reason from errno)
    std::fprintf(stderr, "crawler: error: %s\n", oneLine(e.what()).c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "crawler: internal error: %s\n", oneLine(e.what()).c_str());
    return 1;
  }
  return 0;
}
