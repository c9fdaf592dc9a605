#include "crawler/io/settings_json.hpp"

#include <stdexcept>

namespace crawler::io {

using json = nlohmann::ordered_json;

json fieldsToJson(const core::FieldList& s) {
  json j = json::object();
  for (const core::Field& x : core::listFields(s))
    std::visit([&](const auto& v) { j[x.spec.name] = v; }, x.value);
  return j;
}

void fieldsFromJson(const std::string& where, const json& j, core::FieldList& s,
                    const std::set<std::string>& skip) {
  if (!j.is_object()) throw std::invalid_argument(where + ": must be a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (skip.count(it.key())) continue;
    const json& v = it.value();
    core::FieldValue value;
    if (v.is_number_integer() && v.get<long long>() >= -2147483647LL &&
        v.get<long long>() <= 2147483647LL)
      value = v.get<int>();
    else if (v.is_number())
      value = v.get<double>();
    else if (v.is_string())
      value = v.get<std::string>();
    else
      throw std::invalid_argument(where + ": key '" + it.key() + "' has the wrong type");
    try {
      core::assignField(s, it.key(), value);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ": " + e.what());
    }
  }
}

json methodToJson(const learn::LearnerConfig& c) {
  json j;
  j["method"] = c.method();
  const json settings = fieldsToJson(c.settings());
  for (auto it = settings.begin(); it != settings.end(); ++it) j[it.key()] = it.value();
  return j;
}

learn::LearnerConfig methodFromJson(const std::string& where, const json& j) {
  if (!j.is_object()) throw std::invalid_argument(where + ": must be a JSON object");
  if (!j.contains("method") || !j["method"].is_string())
    throw std::invalid_argument(where + ": needs \"method\" (" + [] {
      std::string list;
      for (const std::string& n : learn::methodNames()) list += (list.empty() ? "" : ", ") + n;
      return list;
    }() + ")");
  std::unique_ptr<learn::LearnerConfig> c;
  try {
    c = std::make_unique<learn::LearnerConfig>(j["method"].get<std::string>());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
  fieldsFromJson(where, j, c->settings(), {"method"});
  return *c;
}

json learnerConfigJson(const learn::LearnerConfig& c) {
  json j;
  j["method"] = c.method();
  j["settings"] = fieldsToJson(c.settings());
  j["eval"] = {{"every", c.eval.every},
               {"episodes", c.eval.episodes},
               {"episode_steps", c.eval.episode_steps}};
  return j;
}

std::vector<ConfigDifference> configDifferences(const learn::LearnerConfig& a,
                                                const learn::LearnerConfig& b) {
  const json fa = learnerConfigJson(a).flatten(), fb = learnerConfigJson(b).flatten();
  std::vector<ConfigDifference> out;
  if (a.method() != b.method()) return {{"/method", fa["/method"].dump(), fb["/method"].dump()}};
  for (const auto& [pointer, value] : fa.items())
    if (!fb.contains(pointer) || fb[pointer] != value)
      out.push_back({pointer, value.dump(), fb.value(pointer, json()).dump()});
  return out;
}

}  // namespace crawler::io
