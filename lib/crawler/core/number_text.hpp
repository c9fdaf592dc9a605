// The one numeric rule of every source (issue 23): command-line flags, options files, experiment
// and preset JSON, policy files and Python keywords all read numbers through these functions, so
// a number means the same wherever it is written and is refused with the same message.
//   - Decimal only: "02000" is 2000 (never octal), "0x10" and "0b1" are refused.
//   - Integers are digits with an optional sign; exponent and fraction forms ("1e3", "2.0") are
//     for real numbers only, so an integer key refuses them instead of rounding or truncating.
//   - Real numbers: [sign] digits [. digits] [e|E [sign] digits] (".5" and "5." too); "inf",
//     "nan" and hex floats are refused; a value that overflows is refused.
//   - Surrounding spaces and tabs are accepted on both sides, never inside.
//   - Every value is range-checked; the message names the key and the closed range.
// The error is std::invalid_argument("KEY must be ..., not 'TEXT'"); a caller adds the file and
// line in front.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

namespace crawler::core {

// A number as its source typed it, before the key's rule is applied: JSON and Python tell an
// integer literal from a real one; text is classified by its grammar.
struct SourceNumber {
  enum class Kind { Integer, Real };
  Kind kind = Kind::Integer;
  bool negative = false;        // Integer: the sign
  std::uint64_t magnitude = 0;  // Integer: |value| (an integer beyond 64 bits is refused earlier)
  double real = 0.0;            // Real: the value
  std::string text;             // as written, for messages

  static SourceNumber integer(std::int64_t v);
  static SourceNumber unsignedInteger(std::uint64_t v);
  static SourceNumber realNumber(double v);
};

// Classifies text by the grammar above. Throws std::invalid_argument naming `key` when it is not
// a decimal number at all.
SourceNumber numberFromText(const std::string& key, const std::string& text);

// The key's rule: an integer in [min, max] (a Real is refused), or a real in [min, max] (an
// Integer is accepted). Throw std::invalid_argument("KEY must be ...").
std::int64_t wholeNumber(const std::string& key, const SourceNumber& n, std::int64_t min,
                         std::int64_t max);
std::uint64_t unsignedNumber(const std::string& key, const SourceNumber& n,
                             std::uint64_t min = 0,
                             std::uint64_t max = std::numeric_limits<std::uint64_t>::max());
double realNumber(const std::string& key, const SourceNumber& n, double min, double max);

// Text in, value out: numberFromText then the key's rule.
inline std::int64_t wholeFromText(const std::string& key, const std::string& text,
                                  std::int64_t min, std::int64_t max) {
  return wholeNumber(key, numberFromText(key, text), min, max);
}
inline std::uint64_t unsignedFromText(const std::string& key, const std::string& text,
                                      std::uint64_t min = 0,
                                      std::uint64_t max = std::numeric_limits<std::uint64_t>::max()) {
  return unsignedNumber(key, numberFromText(key, text), min, max);
}
inline double realFromText(const std::string& key, const std::string& text, double min,
                           double max) {
  return realNumber(key, numberFromText(key, text), min, max);
}

// A finite number in the shortest decimal that reads back exactly; whole numbers in full
// (100000, not 1e+05). What options.toml, config files and messages write.
std::string shortestText(double v);

// v in `digits` significant digits as an iostream writes it at that precision (12.5, 0.1234567891,
// 1e-05), NaN as "nan": what the experiments' CSV files, plot scripts and progress lines write.
std::string significantText(double v, int digits = 10);

// The range as the messages print it: "[1, 1099511627776]".
std::string rangeText(double min, double max);

}  // namespace crawler::core
