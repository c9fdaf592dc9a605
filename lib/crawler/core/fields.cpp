#include "crawler/core/fields.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "crawler/core/number_text.hpp"

namespace crawler::core {

namespace {

// The visitors see non-const fields; the readers below never write through them.
FieldList& mutableFields(const FieldList& s) {
  return const_cast<FieldList&>(s);
}

class Lister : public FieldVisitor {
 public:
  std::vector<Field> out;
  // (emplace of a built Setting: GCC 12 reports a false maybe-uninitialized on the brace form)
  void visit(const FieldSpec& spec, int& v) override { add(spec, FieldValue(v)); }
  void visit(const FieldSpec& spec, double& v) override { add(spec, FieldValue(v)); }
  void visit(const FieldSpec& spec, std::string& v) override { add(spec, FieldValue(v)); }

 private:
  void add(const FieldSpec& spec, FieldValue value) {
    Field s;
    s.spec = spec;
    s.value = std::move(value);
    out.push_back(std::move(s));
  }
};

std::string rangeText(const FieldSpec& spec) {
  return "[" + fieldText(spec.min) + ", " + fieldText(spec.max) + "]";
}

void checkNumber(const FieldSpec& spec, double v) {
  if (!std::isfinite(v) || v < spec.min || v > spec.max)
    throw std::invalid_argument(std::string(spec.name) + " must be in " + rangeText(spec) +
                                ", not " + fieldText(v));
}

void checkChoice(const FieldSpec& spec, const std::string& v) {
  if (spec.choices.empty()) return;
  std::string list;
  for (const std::string& c : spec.choices) {
    if (c == v) return;
    list += (list.empty() ? "" : ", ") + c;
  }
  throw std::invalid_argument(std::string(spec.name) + " must be one of " + list + ", not '" + v +
                              "'");
}

class Assigner : public FieldVisitor {
 public:
  Assigner(const std::string& name, const FieldValue& value) : name_(name), value_(value) {}
  bool found = false;
  void visit(const FieldSpec& spec, int& v) override {
    if (name_ != spec.name) return;
    found = true;
    if (const int* i = std::get_if<int>(&value_)) {
      checkNumber(spec, *i);
      v = *i;
      return;
    }
    throw std::invalid_argument(name_ + " must be an integer");
  }
  void visit(const FieldSpec& spec, double& v) override {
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
  void visit(const FieldSpec& spec, std::string& v) override {
    if (name_ != spec.name) return;
    found = true;
    const std::string* s = std::get_if<std::string>(&value_);
    if (!s) throw std::invalid_argument(name_ + " must be text");
    checkChoice(spec, *s);
    v = *s;
  }

 private:
  std::string name_;
  FieldValue value_;
};

class Validator : public FieldVisitor {
 public:
  void visit(const FieldSpec& spec, int& v) override { checkNumber(spec, v); }
  void visit(const FieldSpec& spec, double& v) override { checkNumber(spec, v); }
  void visit(const FieldSpec& spec, std::string& v) override { checkChoice(spec, v); }
};

class Writer : public FieldVisitor {
 public:
  Writer(core::BinaryWriter& w, std::uint32_t version) : w_(w), version_(version) {}
  void visit(const FieldSpec& f, int& v) override {
    if (f.since <= version_) w_.i64(v);
  }
  void visit(const FieldSpec& f, double& v) override {
    if (f.since <= version_) w_.f64(v);
  }
  void visit(const FieldSpec& f, std::string& v) override {
    if (f.since <= version_) w_.str(v);
  }

 private:
  core::BinaryWriter& w_;
  std::uint32_t version_;
};

class Reader : public FieldVisitor {
 public:
  Reader(core::BinaryReader& r, std::uint32_t version) : r_(r), version_(version) {}
  void visit(const FieldSpec& f, int& v) override {
    if (f.since <= version_) v = r_.i32();
  }
  void visit(const FieldSpec& f, double& v) override {
    if (f.since <= version_) v = r_.f64();
  }
  void visit(const FieldSpec& f, std::string& v) override {
    if (f.since <= version_) v = r_.str();
  }

 private:
  core::BinaryReader& r_;
  std::uint32_t version_;
};

}  // namespace

std::vector<Field> listFields(const FieldList& s) {
  Lister l;
  mutableFields(s).fields(l);
  return l.out;
}

void assignField(FieldList& s, const std::string& name, const FieldValue& value) {
  Assigner a(name, value);
  s.fields(a);
  if (!a.found) {
    std::string names;
    for (const Field& x : listFields(s))
      names += (names.empty() ? "" : ", ") + std::string(x.spec.name);
    throw std::invalid_argument("'" + name + "' is not one of its fields (" + names + ")");
  }
}

void assignFieldText(FieldList& s, const std::string& name, const std::string& text) {
  for (const Field& x : listFields(s)) {
    if (name != x.spec.name) continue;
    if (std::holds_alternative<std::string>(x.value)) return assignField(s, name, text);
    return assignField(
        s, name,
        fieldNumber(x.spec, std::holds_alternative<int>(x.value), numberFromText(name, text)));
  }
  assignField(s, name, text);  // not a setting: the error names them
}

FieldValue fieldNumber(const FieldSpec& spec, bool integer, const SourceNumber& n) {
  if (!integer) return realNumber(spec.name, n, spec.min, spec.max);
  constexpr double kIntMin = std::numeric_limits<int>::min(),
                   kIntMax = std::numeric_limits<int>::max();
  const auto lo = static_cast<std::int64_t>(std::ceil(std::max(spec.min, kIntMin)));
  const auto hi = static_cast<std::int64_t>(std::floor(std::min(spec.max, kIntMax)));
  return static_cast<int>(wholeNumber(spec.name, n, lo, hi));
}

void validateFields(const FieldList& s) {
  Validator v;
  mutableFields(s).fields(v);
  s.validateMore();
}

std::string fieldText(const FieldValue& v) {
  if (const int* i = std::get_if<int>(&v)) return std::to_string(*i);
  if (const std::string* s = std::get_if<std::string>(&v)) return *s;
  const double d = std::get<double>(v);
  if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
  return shortestText(d);
}

void writeFields(core::BinaryWriter& w, const FieldList& s, std::uint32_t version) {
  Writer wr(w, version);
  mutableFields(s).fields(wr);
}

void readFields(core::BinaryReader& r, FieldList& s, std::uint32_t version) {
  Reader rd(r, version);
  s.fields(rd);
}

}  // namespace crawler::core
