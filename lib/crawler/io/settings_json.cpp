#include "crawler/io/settings_json.hpp"

#include <stdexcept>

namespace crawler::io {

using json = nlohmann::ordered_json;

core::SourceNumber jsonNumber(const std::string& key, const json& v) {
  if (v.is_number_unsigned()) return core::SourceNumber::unsignedInteger(v.get<std::uint64_t>());
  if (v.is_number_integer()) return core::SourceNumber::integer(v.get<std::int64_t>());
  if (v.is_number_float()) return core::SourceNumber::realNumber(v.get<double>());
  throw std::invalid_argument(key + " must be a number, not " + v.dump());
}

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
    try {
      const core::Field* field = nullptr;
      const std::vector<core::Field> fields = core::listFields(s);
      for (const core::Field& x : fields)
        if (x.spec.name == it.key()) field = &x;
      if (!field) {
        core::assignField(s, it.key(), 0);  // throws, naming the fields
      } else if (std::holds_alternative<std::string>(field->value)) {
        if (!v.is_string())
          throw std::invalid_argument(it.key() + " must be text, not " + v.dump());
        core::assignField(s, it.key(), v.get<std::string>());
      } else {
        core::assignField(s, it.key(),
                          core::fieldNumber(field->spec, std::holds_alternative<int>(field->value),
                                            jsonNumber(it.key(), v)));
      }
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
