// A learner configuration as JSON, from its one field list (learn/settings.hpp): the experiment
// config's method entries, policy.json's "config", summaries and the Python module all go
// through here, so a setting has one spelling everywhere: its name.
#pragma once

#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "crawler/core/number_text.hpp"
#include "crawler/learn/learner.hpp"

namespace crawler::io {

// A JSON number as core/number_text's rule sees it: an integer literal (7, -3) is an Integer, a
// literal with a fraction or exponent (7.0, 1e3) a Real; anything else is refused, naming `key`.
core::SourceNumber jsonNumber(const std::string& key, const nlohmann::ordered_json& v);

// Any field list (core/fields.hpp) as {"name": value, ...} in field order, and back: every key of
// `j` except those in `skip` is set as a field; throws std::invalid_argument "WHERE: ..." for a
// key that is not a field, or a value of the wrong type or out of range.
nlohmann::ordered_json fieldsToJson(const core::FieldList& s);
void fieldsFromJson(const std::string& where, const nlohmann::ordered_json& j, core::FieldList& s,
                    const std::set<std::string>& skip = {});

// A method entry of an experiment config: {"method": NAME, setting: value, ...}.
nlohmann::ordered_json methodToJson(const learn::LearnerConfig& c);
// The same read back (the method's defaults for settings not given; eval left default).
learn::LearnerConfig methodFromJson(const std::string& where, const nlohmann::ordered_json& j);

// policy.json's "config": {"method": NAME, "settings": {...}, "eval": {...}}.
nlohmann::ordered_json learnerConfigJson(const learn::LearnerConfig& c);

// The fields in which two learner configurations differ, as learnerConfigJson names them:
// {"/settings/population", "30", "40"} (JSON pointer, a's value, b's value).
struct ConfigDifference {
  std::string pointer, a, b;
};
std::vector<ConfigDifference> configDifferences(const learn::LearnerConfig& a,
                                                const learn::LearnerConfig& b);

}  // namespace crawler::io
