// Method settings: each learning method keeps its settings in a struct of its own and lists its
// fields once, in MethodSettings::fields(). That one list is the settings' JSON keys (policy.json,
// experiment configs, summaries), their order in checkpoints, their command-line flags
// (`--name` with '-' for '_') and their range checks, so a setting cannot be spelt two ways or
// be forgotten by one of the formats.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "crawler/core/binary_io.hpp"

namespace crawler::learn {

// One setting: its name (JSON key, flag), help text and allowed values.
struct SettingSpec {
  const char* name = "";
  const char* help = "";
  double min = -std::numeric_limits<double>::infinity();  // numbers: closed range
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices = {};  // text: the allowed values
};

// Visits a settings struct's fields: one call per field, in its fixed order.
class SettingVisitor {
 public:
  virtual ~SettingVisitor() = default;
  virtual void visit(const SettingSpec& spec, int& value) = 0;
  virtual void visit(const SettingSpec& spec, double& value) = 0;
  virtual void visit(const SettingSpec& spec, std::string& value) = 0;
};

class MethodSettings {
 public:
  virtual ~MethodSettings() = default;
  virtual std::unique_ptr<MethodSettings> clone() const = 0;
  // Every setting, in a fixed order (the checkpoint's): visitor.visit(spec, field) each.
  virtual void fields(SettingVisitor& visitor) = 0;
  // Checks beyond each field's range (throws std::invalid_argument naming the setting).
  virtual void validateMore() const {}
};

// A settings struct with value semantics: clone() from the copy constructor.
template <class Derived>
class SettingsBase : public MethodSettings {
 public:
  std::unique_ptr<MethodSettings> clone() const override {
    return std::make_unique<Derived>(static_cast<const Derived&>(*this));
  }
};

using SettingValue = std::variant<int, double, std::string>;
struct Setting {
  SettingSpec spec;
  SettingValue value;
};

// The settings in field order, with their current values.
std::vector<Setting> listSettings(const MethodSettings& s);
// Sets one setting by name. Throws std::invalid_argument when `name` is not one of them, the
// value has the wrong type (an int is accepted for a double), is out of range or not a choice.
void assignSetting(MethodSettings& s, const std::string& name, const SettingValue& value);
// The same from text (a command-line value): integers and numbers parsed strictly.
void assignSettingText(MethodSettings& s, const std::string& name, const std::string& text);
// Range and choice checks of every field, then validateMore().
void validateSettings(const MethodSettings& s);

// The value as text: integers in decimal, numbers in the shortest form that reads back exactly.
std::string settingText(const SettingValue& v);

// Checkpoint payload: the values in field order (i64, f64, str).
void writeSettings(core::BinaryWriter& w, const MethodSettings& s);
void readSettings(core::BinaryReader& r, MethodSettings& s);

}  // namespace crawler::learn
