#include "crawler/core/number_text.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace crawler::core {
namespace {

bool digit(char c) { return c >= '0' && c <= '9'; }

std::string quoted(const SourceNumber& n) { return "'" + n.text + "'"; }

// An integer key's range as messages print it, after refusing a real number for it.
template <typename T>
std::string integerRange(const std::string& key, const SourceNumber& n, T min, T max) {
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (n.kind == SourceNumber::Kind::Real)
    throw std::invalid_argument(key + " must be a whole number in " + range +
                                " written without a fraction or exponent, not " + quoted(n));
  return range;
}

[[noreturn]] void outOfRange(const std::string& key, const std::string& range,
                             const SourceNumber& n) {
  throw std::invalid_argument(key + " must be in " + range + ", not " + quoted(n));
}

}  // namespace

std::string significantText(double v, int digits) {
  if (std::isnan(v)) return "nan";
  std::ostringstream o;
  o.precision(digits);
  o << v;
  return o.str();
}

std::string shortestText(double v) {
  char buf[40];
  if (std::floor(v) == v && std::abs(v) < 1e15) {  // whole numbers in full: 100000, not 1e+05
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

SourceNumber SourceNumber::integer(std::int64_t v) {
  SourceNumber n;
  n.negative = v < 0;
  n.magnitude = v < 0 ? std::uint64_t(0) - static_cast<std::uint64_t>(v) : static_cast<std::uint64_t>(v);
  n.text = std::to_string(v);
  return n;
}

SourceNumber SourceNumber::unsignedInteger(std::uint64_t v) {
  SourceNumber n;
  n.magnitude = v;
  n.text = std::to_string(v);
  return n;
}

SourceNumber SourceNumber::realNumber(double v) {
  SourceNumber n;
  n.kind = Kind::Real;
  n.real = v;
  n.text = std::isfinite(v) ? shortestText(v) : (std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf"));
  return n;
}

std::string rangeText(double min, double max) {
  return "[" + shortestText(min) + ", " + shortestText(max) + "]";
}

SourceNumber numberFromText(const std::string& key, const std::string& raw) {
  const std::size_t first = raw.find_first_not_of(" \t");
  const std::size_t last = raw.find_last_not_of(" \t");
  const std::string t = first == std::string::npos ? "" : raw.substr(first, last - first + 1);
  SourceNumber n;
  n.text = t;
  auto bad = [&]() -> SourceNumber {
    throw std::invalid_argument(key + " must be a decimal number, not '" + raw + "'");
  };
  std::size_t i = 0;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  const std::size_t int_begin = i;
  while (i < t.size() && digit(t[i])) ++i;
  const std::size_t int_digits = i - int_begin;
  bool real = false;
  std::size_t frac_digits = 0;
  if (i < t.size() && t[i] == '.') {
    real = true;
    ++i;
    const std::size_t b = i;
    while (i < t.size() && digit(t[i])) ++i;
    frac_digits = i - b;
  }
  if (int_digits + frac_digits == 0) return bad();
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    real = true;
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    const std::size_t b = i;
    while (i < t.size() && digit(t[i])) ++i;
    if (i == b) return bad();
  }
  if (i != t.size()) return bad();
  if (real) {
    errno = 0;
    const double v = std::strtod(t.c_str(), nullptr);
    if (errno == ERANGE && std::isinf(v))
      throw std::invalid_argument(key + " must be a finite number, not '" + raw + "'");
    n.kind = SourceNumber::Kind::Real;
    n.real = v;
    return n;
  }
  n.negative = t[0] == '-';
  std::uint64_t m = 0;
  for (std::size_t k = int_begin; k < t.size(); ++k) {
    const auto d = static_cast<std::uint64_t>(t[k] - '0');
    if (m > (std::numeric_limits<std::uint64_t>::max() - d) / 10)
      throw std::invalid_argument(key + " does not fit in 64 bits: '" + raw + "'");
    m = m * 10 + d;
  }
  n.magnitude = m;
  return n;
}

std::int64_t wholeNumber(const std::string& key, const SourceNumber& n, std::int64_t min,
                         std::int64_t max) {
  const std::string range = integerRange(key, n, min, max);
  constexpr std::uint64_t kLowest = std::uint64_t(1) << 63;  // |INT64_MIN|
  std::int64_t v;
  if (n.negative && n.magnitude > 0) {
    if (n.magnitude > kLowest) outOfRange(key, range, n);
    v = n.magnitude == kLowest ? std::numeric_limits<std::int64_t>::min()
                               : -static_cast<std::int64_t>(n.magnitude);
  } else {
    if (n.magnitude >= kLowest) outOfRange(key, range, n);
    v = static_cast<std::int64_t>(n.magnitude);
  }
  if (v < min || v > max) outOfRange(key, range, n);
  return v;
}

std::uint64_t unsignedNumber(const std::string& key, const SourceNumber& n, std::uint64_t min,
                             std::uint64_t max) {
  const std::string range = integerRange(key, n, min, max);
  if ((n.negative && n.magnitude != 0) || n.magnitude < min || n.magnitude > max)
    outOfRange(key, range, n);
  return n.magnitude;
}

double realNumber(const std::string& key, const SourceNumber& n, double min, double max) {
  double v;
  if (n.kind == SourceNumber::Kind::Real) {
    v = n.real;
  } else {
    v = static_cast<double>(n.magnitude);
    if (n.negative) v = -v;
  }
  if (!std::isfinite(v))
    throw std::invalid_argument(key + " must be a finite number, not " + quoted(n));
  if (v < min || v > max) outOfRange(key, rangeText(min, max), n);
  return v;
}

}  // namespace crawler::core
