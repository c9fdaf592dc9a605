// Field lists: a configuration struct lists its fields once, in FieldList::fields(). That one
// list is the fields' JSON keys (policy.json, experiment configs, summaries, Python keyword
// arguments), their order in checkpoints, their command-line flags (`--name` with '-' for '_')
// and their range checks, so a field cannot be spelt two ways or be forgotten by one of the
// formats. Learning methods' settings (learn/settings.hpp) and the crawler env's configuration
// are field lists.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "crawler/core/binary_io.hpp"
#include "crawler/core/number_text.hpp"

namespace crawler::core {

// One field: its name (JSON key, flag), help text and allowed values.
struct FieldSpec {
  const char* name = "";
  const char* help = "";
  double min = -std::numeric_limits<double>::infinity();  // numbers: closed range
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices = {};  // text: the allowed values
  // The checkpoint format version (learn/checkpoint.hpp) that added the field, 0 for the
  // fields of the first format read. A payload of an older format lacks it: readFields leaves
  // it at the value it has (the default, which must mean what the older program did) and
  // writeFields, writing that format, leaves it out.
  std::uint32_t since = 0;
};

// Visits a field list: one call per field, in its fixed order.
class FieldVisitor {
 public:
  virtual ~FieldVisitor() = default;
  virtual void visit(const FieldSpec& spec, int& value) = 0;
  virtual void visit(const FieldSpec& spec, double& value) = 0;
  virtual void visit(const FieldSpec& spec, std::string& value) = 0;
};

class FieldList {
 public:
  virtual ~FieldList() = default;
  // Every field, in a fixed order (the checkpoint's): visitor.visit(spec, field) each.
  virtual void fields(FieldVisitor& visitor) = 0;
  // Checks beyond each field's range (throws std::invalid_argument naming the field).
  virtual void validateMore() const {}

 protected:
  FieldList() = default;
  FieldList(const FieldList&) = default;
  FieldList& operator=(const FieldList&) = default;
};

using FieldValue = std::variant<int, double, std::string>;
struct Field {
  FieldSpec spec;
  FieldValue value;
};

// The fields in order, with their current values.
std::vector<Field> listFields(const FieldList& s);
// Sets one field by name. Throws std::invalid_argument when `name` is not one of them, the
// value has the wrong type (an int is accepted for a double), is out of range or not a choice.
void assignField(FieldList& s, const std::string& name, const FieldValue& value);
// The same from text (a command-line value), read by core/number_text's one rule.
void assignFieldText(FieldList& s, const std::string& name, const std::string& text);
// A number from any source as the value of a numeric field: an int field takes integers only
// (core::wholeNumber), a double field any number; both range-checked by `spec`.
FieldValue fieldNumber(const FieldSpec& spec, bool integer, const SourceNumber& n);
// Range and choice checks of every field, then validateMore().
void validateFields(const FieldList& s);

// The value as text: integers in decimal, numbers in the shortest form that reads back exactly.
std::string fieldText(const FieldValue& v);

// Checkpoint payload: the values in field order (i64, f64, str), of the fields a payload of
// format `version` holds (FieldSpec::since <= version; every field by default).
constexpr std::uint32_t kEveryField = 0xffffffffu;
void writeFields(core::BinaryWriter& w, const FieldList& s, std::uint32_t version = kEveryField);
void readFields(core::BinaryReader& r, FieldList& s, std::uint32_t version = kEveryField);

}  // namespace crawler::core
