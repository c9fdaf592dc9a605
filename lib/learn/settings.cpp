#include "crawler/learn/settings.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace crawler::learn {

namespace {

// The visitors see non-const fields; the readers below never write through them.
MethodSettings& mutableSettings(const MethodSettings& s) {
  return const_cast<MethodSettings&>(s);
}

class Lister : public SettingVisitor {
 public:
  std::vector<Setting> out;
  // (emplace of a built Setting: GCC 12 reports a false maybe-uninitialized on the brace form)
  void visit(const SettingSpec& spec, int& v) override { add(spec, SettingValue(v)); }
  void visit(const SettingSpec& spec, double& v) override { add(spec, SettingValue(v)); }
  void visit(const SettingSpec& spec, std::string& v) override { add(spec, SettingValue(v)); }

 private:
  void add(const SettingSpec& spec, SettingValue value) {
    Setting s;
    s.spec = spec;
    s.value = std::move(value);
    out.push_back(std::move(s));
  }
};

std::string rangeText(const SettingSpec& spec) {
  return "[" + settingText(spec.min) + ", " + settingText(spec.max) + "]";
}

void checkNumber(const SettingSpec& spec, double v) {
  if (!std::isfinite(v) || v < spec.min || v > spec.max)
    throw std::invalid_argument(std::string(spec.name) + " must be in " + rangeText(spec) +
                                ", not " + settingText(v));
}

void checkChoice(const SettingSpec& spec, const std::string& v) {
  if (spec.choices.empty()) return;
  std::string list;
  for (const std::string& c : spec.choices) {
    if (c == v) return;
    list += (list.empty() ? "" : ", ") + c;
  }
  throw std::invalid_argument(std::string(spec.name) + " must be one of " + list + ", not '" + v +
                              "'");
}

class Assigner : public SettingVisitor {
 public:
  Assigner(const std::string& name, const SettingValue& value) : name_(name), value_(value) {}
  bool found = false;
  void visit(const SettingSpec& spec, int& v) override {
    if (name_ != spec.name) return;
    found = true;
    if (const int* i = std::get_if<int>(&value_)) {
      checkNumber(spec, *i);
      v = *i;
      return;
    }
    throw std::invalid_argument(name_ + " must be an integer");
  }
  void visit(const SettingSpec& spec, double& v) override {
    if (name_ != spec.name) return;
    found = true;
    double d;
    if (const int* i = std::get_if<int>(&value_))
      d = *i;
    else if (const double* x = std::get_if<double>(&value_))
      d = *x;
    else
      throw std::invalid_argument(name_ + " must be a number");
    checkNumber(spec, d);
    v = d;
  }
  void visit(const SettingSpec& spec, std::string& v) override {
    if (name_ != spec.name) return;
    found = true;
    const std::string* s = std::get_if<std::string>(&value_);
    if (!s) throw std::invalid_argument(name_ + " must be text");
    checkChoice(spec, *s);
    v = *s;
  }

 private:
  std::string name_;
  SettingValue value_;
};

class Validator : public SettingVisitor {
 public:
  void visit(const SettingSpec& spec, int& v) override { checkNumber(spec, v); }
  void visit(const SettingSpec& spec, double& v) override { checkNumber(spec, v); }
  void visit(const SettingSpec& spec, std::string& v) override { checkChoice(spec, v); }
};

class Writer : public SettingVisitor {
 public:
  explicit Writer(core::BinaryWriter& w) : w_(w) {}
  void visit(const SettingSpec&, int& v) override { w_.i64(v); }
  void visit(const SettingSpec&, double& v) override { w_.f64(v); }
  void visit(const SettingSpec&, std::string& v) override { w_.str(v); }

 private:
  core::BinaryWriter& w_;
};

class Reader : public SettingVisitor {
 public:
  explicit Reader(core::BinaryReader& r) : r_(r) {}
  void visit(const SettingSpec&, int& v) override { v = r_.i32(); }
  void visit(const SettingSpec&, double& v) override { v = r_.f64(); }
  void visit(const SettingSpec&, std::string& v) override { v = r_.str(); }

 private:
  core::BinaryReader& r_;
};

}  // namespace

std::vector<Setting> listSettings(const MethodSettings& s) {
  Lister l;
  mutableSettings(s).fields(l);
  return l.out;
}

void assignSetting(MethodSettings& s, const std::string& name, const SettingValue& value) {
  Assigner a(name, value);
  s.fields(a);
  if (!a.found) {
    std::string names;
    for (const Setting& x : listSettings(s)) names += (names.empty() ? "" : ", ") + std::string(x.spec.name);
    throw std::invalid_argument("'" + name + "' is not one of its settings (" + names + ")");
  }
}

void assignSettingText(MethodSettings& s, const std::string& name, const std::string& text) {
  for (const Setting& x : listSettings(s)) {
    if (name != x.spec.name) continue;
    if (std::holds_alternative<std::string>(x.value)) return assignSetting(s, name, text);
    errno = 0;
    char* end = nullptr;
    if (std::holds_alternative<int>(x.value)) {
      const long long v = std::strtoll(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || errno == ERANGE || v < -2147483647LL || v > 2147483647LL)
        throw std::invalid_argument(name + " must be an integer, not '" + text + "'");
      return assignSetting(s, name, static_cast<int>(v));
    }
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0')
      throw std::invalid_argument(name + " must be a number, not '" + text + "'");
    return assignSetting(s, name, v);
  }
  assignSetting(s, name, text);  // not a setting: the error names them
}

void validateSettings(const MethodSettings& s) {
  Validator v;
  mutableSettings(s).fields(v);
  s.validateMore();
}

std::string settingText(const SettingValue& v) {
  if (const int* i = std::get_if<int>(&v)) return std::to_string(*i);
  if (const std::string* s = std::get_if<std::string>(&v)) return *s;
  const double d = std::get<double>(v);
  if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
  char buf[40];
  if (std::floor(d) == d && std::abs(d) < 1e15) {  // whole numbers in full: 100000, not 1e+05
    std::snprintf(buf, sizeof buf, "%.0f", d);
    return buf;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, d);
    if (std::strtod(buf, nullptr) == d) break;
  }
  return buf;
}

void writeSettings(core::BinaryWriter& w, const MethodSettings& s) {
  Writer wr(w);
  mutableSettings(s).fields(wr);
}

void readSettings(core::BinaryReader& r, MethodSettings& s) {
  Reader rd(r);
  s.fields(rd);
}

}  // namespace crawler::learn
