// core/fields: a field list's one list of fields is its listing, its assignment by name (values
// and command-line text), its range and choice checks, its text and its checkpoint payload.
// Every refusal names the field.
#include "crawler/core/fields.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace crawler::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A field list of every kind: bounded int and double, text with and without choices, an
// unbounded int and double, and a cross-field rule.
struct Demo : FieldList {
  int count = 3;
  double rate = 0.5;
  std::string mode = "fast";
  std::string note = "hello";
  int offset = 0;
  double scale = 1.0;

  void fields(FieldVisitor& v) override {
    v.visit({"count", "how many", 1, 100}, count);
    v.visit({"rate", "a rate in [0, 1]", 0, 1}, rate);
    v.visit({"mode", "fast or slow", -kInf, kInf, {"fast", "slow"}}, mode);
    v.visit({"note", "free text"}, note);
    v.visit({"offset", "any int"}, offset);
    v.visit({"scale", "any finite number"}, scale);
  }
  void validateMore() const override {
    if (mode == "slow" && count > 10)
      throw std::invalid_argument("count must be at most 10 when mode is slow, not " +
                                  std::to_string(count));
  }
};

// The message of the std::invalid_argument `f` throws ("" and a failure when it throws none).
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument";
  return "";
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

std::uint64_t bitsOf(double d) {
  std::uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}

TEST(Fields, ListFieldsGivesEveryFieldInOrderWithItsSpecAndValue) {
  Demo d;
  d.count = 42;
  d.note = "changed";
  const std::vector<Field> f = listFields(d);
  ASSERT_EQ(f.size(), 6u);
  const char* names[] = {"count", "rate", "mode", "note", "offset", "scale"};
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_STREQ(f[i].spec.name, names[i]);
  EXPECT_EQ(std::get<int>(f[0].value), 42);
  EXPECT_EQ(std::get<double>(f[1].value), 0.5);
  EXPECT_EQ(std::get<std::string>(f[2].value), "fast");
  EXPECT_EQ(std::get<std::string>(f[3].value), "changed");
  EXPECT_EQ(std::get<int>(f[4].value), 0);
  EXPECT_EQ(std::get<double>(f[5].value), 1.0);
  EXPECT_STREQ(f[0].spec.help, "how many");
  EXPECT_EQ(f[0].spec.min, 1);
  EXPECT_EQ(f[0].spec.max, 100);
  EXPECT_EQ(f[2].spec.choices, (std::vector<std::string>{"fast", "slow"}));
  EXPECT_TRUE(f[3].spec.choices.empty());
  EXPECT_EQ(f[4].spec.min, -kInf);  // the defaults: unbounded
  EXPECT_EQ(f[4].spec.max, kInf);
  // listing changes nothing
  EXPECT_EQ(d.count, 42);
  EXPECT_EQ(d.note, "changed");
}

TEST(Fields, AssignFieldSetsTheNamedFieldOnly) {
  Demo d;
  assignField(d, "count", 7);
  assignField(d, "rate", 0.25);
  assignField(d, "mode", std::string("slow"));
  assignField(d, "note", std::string(""));
  EXPECT_EQ(d.count, 7);
  EXPECT_EQ(d.rate, 0.25);
  EXPECT_EQ(d.mode, "slow");
  EXPECT_EQ(d.note, "");
  EXPECT_EQ(d.offset, 0);
  EXPECT_EQ(d.scale, 1.0);
  // an int is accepted for a double
  assignField(d, "scale", -12);
  EXPECT_EQ(d.scale, -12.0);
}

TEST(Fields, AssignFieldRefusesTheWrongTypeNamingTheField) {
  Demo d;
  EXPECT_EQ(refusal([&] { assignField(d, "count", 2.0); }), "count must be an integer");
  EXPECT_EQ(refusal([&] { assignField(d, "count", std::string("2")); }), "count must be an integer");
  EXPECT_EQ(refusal([&] { assignField(d, "rate", std::string("0.5")); }), "rate must be a number");
  EXPECT_EQ(refusal([&] { assignField(d, "mode", 1); }), "mode must be text");
  EXPECT_EQ(refusal([&] { assignField(d, "note", 0.5); }), "note must be text");
  // nothing changed
  EXPECT_EQ(d.count, 3);
  EXPECT_EQ(d.rate, 0.5);
  EXPECT_EQ(d.mode, "fast");
  EXPECT_EQ(d.note, "hello");
}

TEST(Fields, RangesAreClosedAndARefusalNamesFieldRangeAndValue) {
  Demo d;
  assignField(d, "count", 1);
  EXPECT_EQ(d.count, 1);
  assignField(d, "count", 100);
  EXPECT_EQ(d.count, 100);
  assignField(d, "rate", 0.0);
  EXPECT_EQ(d.rate, 0.0);
  assignField(d, "rate", 1);
  EXPECT_EQ(d.rate, 1.0);
  assignField(d, "rate", -0.0);  // -0 == 0 is in [0, 1]
  EXPECT_EQ(d.rate, 0.0);
  d = Demo();
  EXPECT_EQ(refusal([&] { assignField(d, "count", 0); }), "count must be in [1, 100], not 0");
  EXPECT_EQ(refusal([&] { assignField(d, "count", 101); }), "count must be in [1, 100], not 101");
  EXPECT_EQ(refusal([&] { assignField(d, "rate", std::nextafter(1.0, 2.0)); }),
            "rate must be in [0, 1], not 1.0000000000000002");
  EXPECT_EQ(refusal([&] { assignField(d, "rate", -1e-300); }),
            "rate must be in [0, 1], not -1e-300");
  EXPECT_EQ(d.count, 3);
  EXPECT_EQ(d.rate, 0.5);
  // unbounded fields still take finite numbers only
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(refusal([&] { assignField(d, "scale", kInf); }), "scale must be in [-inf, inf], not inf");
  EXPECT_TRUE(startsWith(refusal([&] { assignField(d, "scale", nan); }), "scale must be in"));
  EXPECT_TRUE(startsWith(refusal([&] { assignField(d, "rate", nan); }), "rate must be in [0, 1]"));
  EXPECT_EQ(d.scale, 1.0);
  assignField(d, "scale", std::numeric_limits<double>::max());
  EXPECT_EQ(d.scale, std::numeric_limits<double>::max());
  assignField(d, "offset", std::numeric_limits<int>::min());
  EXPECT_EQ(d.offset, std::numeric_limits<int>::min());
}

TEST(Fields, TextFieldsWithChoicesTakeOnlyThose) {
  Demo d;
  assignField(d, "mode", std::string("slow"));
  EXPECT_EQ(d.mode, "slow");
  EXPECT_EQ(refusal([&] { assignField(d, "mode", std::string("medium")); }),
            "mode must be one of fast, slow, not 'medium'");
  EXPECT_EQ(refusal([&] { assignField(d, "mode", std::string("Fast")); }),
            "mode must be one of fast, slow, not 'Fast'");
  EXPECT_EQ(refusal([&] { assignFieldText(d, "mode", " fast"); }),
            "mode must be one of fast, slow, not ' fast'");
  EXPECT_EQ(d.mode, "slow");
  // without choices any text, kept verbatim
  const std::string odd = std::string(" a\0b ", 5);
  assignField(d, "note", odd);
  EXPECT_EQ(d.note, odd);
  assignFieldText(d, "note", "  1e3 ");
  EXPECT_EQ(d.note, "  1e3 ");
}

TEST(Fields, AnUnknownNameIsRefusedListingTheFields) {
  Demo d;
  const std::string expected =
      "'speed' is not one of its fields (count, rate, mode, note, offset, scale)";
  EXPECT_EQ(refusal([&] { assignField(d, "speed", 1); }), expected);
  EXPECT_EQ(refusal([&] { assignFieldText(d, "speed", "1"); }), expected);
  EXPECT_TRUE(startsWith(refusal([&] { assignField(d, "Count", 1); }), "'Count' is not one"));
  EXPECT_TRUE(startsWith(refusal([&] { assignFieldText(d, "", "1"); }), "'' is not one"));
}

TEST(Fields, AssignFieldTextReadsNumbersByTheOneRule) {
  Demo d;
  assignFieldText(d, "count", "42");
  EXPECT_EQ(d.count, 42);
  assignFieldText(d, "count", " 7\t");
  EXPECT_EQ(d.count, 7);
  assignFieldText(d, "count", "007");  // decimal, never octal
  EXPECT_EQ(d.count, 7);
  assignFieldText(d, "count", "+9");
  EXPECT_EQ(d.count, 9);
  assignFieldText(d, "rate", "0.25");
  EXPECT_EQ(d.rate, 0.25);
  assignFieldText(d, "rate", ".5");
  EXPECT_EQ(d.rate, 0.5);
  assignFieldText(d, "rate", "1");  // an integer for a double
  EXPECT_EQ(d.rate, 1.0);
  assignFieldText(d, "rate", "25e-2");
  EXPECT_EQ(d.rate, 0.25);
  assignFieldText(d, "offset", "-5");
  EXPECT_EQ(d.offset, -5);
  assignFieldText(d, "offset", "2147483647");
  EXPECT_EQ(d.offset, 2147483647);
  // refusals name the field (and a range refusal the range)
  const Demo before = d;
  EXPECT_EQ(refusal([&] { assignFieldText(d, "count", "0"); }), "count must be in [1, 100], not '0'");
  EXPECT_EQ(refusal([&] { assignFieldText(d, "count", "2.0"); }),
            "count must be a whole number in [1, 100] written without a fraction or exponent, "
            "not '2.0'");
  EXPECT_TRUE(startsWith(refusal([&] { assignFieldText(d, "count", "1e1"); }),
                         "count must be a whole number"));
  for (const char* bad : {"0x10", "abc", "", " ", "1 2", "--1", "1,5"})
    EXPECT_EQ(refusal([&] { assignFieldText(d, "count", bad); }),
              std::string("count must be a decimal number, not '") + bad + "'");
  EXPECT_EQ(refusal([&] { assignFieldText(d, "rate", "1.5"); }), "rate must be in [0, 1], not '1.5'");
  EXPECT_EQ(refusal([&] { assignFieldText(d, "rate", "nan"); }),
            "rate must be a decimal number, not 'nan'");
  EXPECT_EQ(refusal([&] { assignFieldText(d, "scale", "inf"); }),
            "scale must be a decimal number, not 'inf'");
  EXPECT_EQ(refusal([&] { assignFieldText(d, "scale", "1e999"); }),
            "scale must be a finite number, not '1e999'");
  const std::string too_big = refusal([&] { assignFieldText(d, "offset", "2147483648"); });
  EXPECT_TRUE(startsWith(too_big, "offset must be in [")) << too_big;
  EXPECT_NE(too_big.find(", 2147483647], not '2147483648'"), std::string::npos) << too_big;
  EXPECT_TRUE(startsWith(refusal([&] { assignFieldText(d, "offset", "99999999999999999999"); }),
                         "offset does not fit in 64 bits"));
  EXPECT_EQ(d.count, before.count);
  EXPECT_EQ(d.rate, before.rate);
  EXPECT_EQ(d.scale, before.scale);
  EXPECT_EQ(d.offset, before.offset);
}

TEST(Fields, FieldTextIsDecimalAndTheShortestExactForm) {
  EXPECT_EQ(fieldText(42), "42");
  EXPECT_EQ(fieldText(-7), "-7");
  EXPECT_EQ(fieldText(std::numeric_limits<int>::min()), "-2147483648");
  EXPECT_EQ(fieldText(std::string("fast")), "fast");
  EXPECT_EQ(fieldText(std::string("")), "");
  EXPECT_EQ(fieldText(0.1), "0.1");
  EXPECT_EQ(fieldText(0.5), "0.5");
  EXPECT_EQ(fieldText(100000.0), "100000");  // whole numbers in full
  EXPECT_EQ(fieldText(2.0), "2");
  EXPECT_EQ(fieldText(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(fieldText(1e20), "1e+20");
  EXPECT_EQ(fieldText(kInf), "inf");
  EXPECT_EQ(fieldText(-kInf), "-inf");
}

TEST(Fields, EveryFiniteDoubleReadsBackExactlyFromItsText) {
  // fieldText -> assignFieldText is the identity, bit for bit, on a double field
  const double values[] = {0.0,
                           -0.0,
                           0.1,
                           -2.5,
                           1.0 / 3.0,
                           3.141592653589793,
                           1e-300,
                           std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::min(),
                           std::numeric_limits<double>::max(),
                           -std::numeric_limits<double>::max(),
                           123456789012345.0,
                           1e15,
                           9007199254740993.0,
                           std::nextafter(1.0, 2.0)};
  for (double v : values) {
    Demo d;
    assignFieldText(d, "scale", fieldText(v));
    EXPECT_EQ(bitsOf(d.scale), bitsOf(v)) << fieldText(v);
  }
  // and every int on an int field (its range permitting)
  for (int v : {0, -1, 1, 99, -2147483647, 2147483647}) {
    Demo d;
    assignFieldText(d, "offset", fieldText(v));
    EXPECT_EQ(d.offset, v);
  }
}

TEST(Fields, FieldNumberTakesTheIntegersOfAFractionalRange) {
  const FieldSpec spec{"k", "", 0.5, 3.5};
  EXPECT_EQ(std::get<int>(fieldNumber(spec, true, SourceNumber::integer(1))), 1);
  EXPECT_EQ(std::get<int>(fieldNumber(spec, true, SourceNumber::integer(3))), 3);
  EXPECT_EQ(refusal([&] { fieldNumber(spec, true, SourceNumber::integer(0)); }),
            "k must be in [1, 3], not '0'");
  EXPECT_EQ(refusal([&] { fieldNumber(spec, true, SourceNumber::integer(4)); }),
            "k must be in [1, 3], not '4'");
  EXPECT_TRUE(startsWith(refusal([&] { fieldNumber(spec, true, SourceNumber::realNumber(2.0)); }),
                         "k must be a whole number in [1, 3]"));
  // a double field: integers and reals, in the closed range
  EXPECT_EQ(std::get<double>(fieldNumber(spec, false, SourceNumber::integer(2))), 2.0);
  EXPECT_EQ(std::get<double>(fieldNumber(spec, false, SourceNumber::realNumber(3.5))), 3.5);
  EXPECT_EQ(std::get<double>(fieldNumber(spec, false, SourceNumber::realNumber(0.5))), 0.5);
  EXPECT_EQ(refusal([&] { fieldNumber(spec, false, SourceNumber::realNumber(0.25)); }),
            "k must be in [0.5, 3.5], not '0.25'");
  EXPECT_TRUE(startsWith(
      refusal([&] { fieldNumber(spec, false, SourceNumber::realNumber(std::nan(""))); }),
      "k must be a finite number"));
}

TEST(Fields, ValidateFieldsChecksEveryFieldThenValidateMore) {
  Demo ok;
  EXPECT_NO_THROW(validateFields(ok));
  {
    Demo d;
    d.count = 0;  // set behind assignField's back, as a checkpoint reader or a caller may
    EXPECT_EQ(refusal([&] { validateFields(d); }), "count must be in [1, 100], not 0");
  }
  {
    Demo d;
    d.rate = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(startsWith(refusal([&] { validateFields(d); }), "rate must be in [0, 1]"));
  }
  {
    Demo d;
    d.mode = "medium";
    EXPECT_EQ(refusal([&] { validateFields(d); }), "mode must be one of fast, slow, not 'medium'");
  }
  {
    Demo d;  // each field valid on its own; the cross-field rule refuses
    d.mode = "slow";
    d.count = 50;
    EXPECT_EQ(refusal([&] { validateFields(d); }), "count must be at most 10 when mode is slow, not 50");
    d.count = 10;
    EXPECT_NO_THROW(validateFields(d));
  }
  {
    Demo d;  // both broken: the field's own check comes first
    d.mode = "slow";
    d.count = 500;
    EXPECT_EQ(refusal([&] { validateFields(d); }), "count must be in [1, 100], not 500");
  }
}

TEST(Fields, CheckpointPayloadIsTheValuesInFieldOrder) {
  Demo d;
  d.count = 17;
  d.rate = 0.125;
  d.mode = "slow";
  d.note = std::string("x\0y", 3);
  d.offset = -40;
  d.scale = -0.0;
  BinaryWriter w;
  writeFields(w, d);
  // the layout: i64, f64, str, str, i64, f64
  BinaryReader r(w.bytes(), "fields.bin");
  EXPECT_EQ(r.i64(), 17);
  EXPECT_EQ(r.f64(), 0.125);
  EXPECT_EQ(r.str(), "slow");
  EXPECT_EQ(r.str(), std::string("x\0y", 3));
  EXPECT_EQ(r.i64(), -40);
  EXPECT_EQ(bitsOf(r.f64()), bitsOf(-0.0));
  EXPECT_TRUE(r.atEnd());
  // and back into a fresh list
  Demo back;
  BinaryReader r2(w.bytes(), "fields.bin");
  readFields(r2, back);
  EXPECT_TRUE(r2.atEnd());
  EXPECT_EQ(back.count, 17);
  EXPECT_EQ(back.rate, 0.125);
  EXPECT_EQ(back.mode, "slow");
  EXPECT_EQ(back.note, d.note);
  EXPECT_EQ(back.offset, -40);
  EXPECT_EQ(bitsOf(back.scale), bitsOf(-0.0));
}

// A field added in a later format (FieldSpec::since) is left out of an older payload, written
// or read: the older payload reads into the list with that field at its value, and the rest
// in order.
struct Grown : FieldList {
  int count = 3;
  double added = 0.0;  // since format 5
  std::string mode = "fast";
  void fields(FieldVisitor& v) override {
    v.visit({"count", "how many", 1, 100}, count);
    v.visit({"added", "since 5", 0, 10, {}, 5}, added);
    v.visit({"mode", "fast or slow", -kInf, kInf, {"fast", "slow"}}, mode);
  }
};

TEST(Fields, AFieldAddedLaterIsLeftOutOfAnOlderPayload) {
  Grown g;
  g.count = 7;
  g.added = 2.5;
  g.mode = "slow";
  BinaryWriter old4, new5;
  writeFields(old4, g, 4);
  writeFields(new5, g, 5);
  BinaryReader r4(old4.bytes(), "old.bin");
  EXPECT_EQ(r4.i64(), 7);
  EXPECT_EQ(r4.str(), "slow");
  EXPECT_TRUE(r4.atEnd());
  Grown back4;
  BinaryReader b4(old4.bytes(), "old.bin");
  readFields(b4, back4, 4);
  EXPECT_TRUE(b4.atEnd());
  EXPECT_EQ(back4.count, 7);
  EXPECT_EQ(back4.added, 0.0);  // its default
  EXPECT_EQ(back4.mode, "slow");
  Grown back5;
  BinaryReader b5(new5.bytes(), "new.bin");
  readFields(b5, back5);  // every field, the default
  EXPECT_TRUE(b5.atEnd());
  EXPECT_EQ(back5.added, 2.5);
  EXPECT_EQ(new5.bytes().size(), old4.bytes().size() + 8);
  // an older payload read as a newer one is short: corrupt, not misread
  Grown wrong;
  BinaryReader w4(old4.bytes(), "old.bin");
  EXPECT_THROW(readFields(w4, wrong, 5), CorruptDataError);
}

TEST(Fields, ACorruptPayloadIsACorruptDataError) {
  Demo d;
  BinaryWriter w;
  writeFields(w, d);
  for (std::size_t n = 0; n < w.bytes().size(); ++n) {
    Demo back;
    BinaryReader r(w.bytes().substr(0, n), "cut.ckpt");
    EXPECT_THROW(readFields(r, back), CorruptDataError) << n;
  }
  // an int field stored beyond the int range
  BinaryWriter big;
  big.i64(std::int64_t(1) << 40);
  Demo back;
  BinaryReader r(big.bytes(), "big.ckpt");
  try {
    readFields(r, back);
    ADD_FAILURE() << "no CorruptDataError";
  } catch (const CorruptDataError& e) {
    EXPECT_STREQ(e.what(), "big.ckpt: corrupt checkpoint: integer out of range");
  }
}

}  // namespace
}  // namespace crawler::core

namespace crawler::core {
namespace {

// An int field without bounds takes every int from assignField, INT_MIN included, and reads
// INT_MIN back from its own text (the text range was once clamped to -INT_MAX).
TEST(Fields, TheLowestIntReadsBackFromItsText) {
  Demo d;
  assignFieldText(d, "offset", fieldText(std::numeric_limits<int>::min()));
  EXPECT_EQ(d.offset, std::numeric_limits<int>::min());
  const std::string below = refusal([&] { assignFieldText(d, "offset", "-2147483649"); });
  EXPECT_TRUE(startsWith(below, "offset must be in [-2147483648, 2147483647]")) << below;
}

}  // namespace
}  // namespace crawler::core
