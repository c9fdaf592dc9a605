// core/number_text: the one numeric rule of flags, options files, JSON and Python keywords.
#include "crawler/core/number_text.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace crawler::core {
namespace {

std::string error(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(NumberText, IntegersAreDecimalAsWritten) {
  EXPECT_EQ(wholeFromText("steps", "02000", 1, 100000), 2000);  // not octal 1024
  EXPECT_EQ(wholeFromText("episodes", "010", 1, 100), 10);       // not 8
  EXPECT_EQ(wholeFromText("k", "-7", -10, 10), -7);
  EXPECT_EQ(wholeFromText("k", "+7", -10, 10), 7);
  EXPECT_EQ(wholeFromText("k", "-0", 0, 10), 0);
  EXPECT_EQ(unsignedFromText("seed", "18446744073709551615"),
            std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(wholeFromText("k", "-9223372036854775808", std::numeric_limits<std::int64_t>::min(), 0),
            std::numeric_limits<std::int64_t>::min());
}

TEST(NumberText, SpacesAroundAreAcceptedOnBothSidesNeverInside) {
  EXPECT_EQ(wholeFromText("steps", " 600", 1, 1000), 600);
  EXPECT_EQ(wholeFromText("steps", "600 ", 1, 1000), 600);
  EXPECT_EQ(wholeFromText("steps", "\t600\t", 1, 1000), 600);
  EXPECT_NE(error([] { wholeFromText("steps", "6 00", 1, 1000); }), "");
  EXPECT_NE(error([] { wholeFromText("steps", "- 6", -10, 10); }), "");
}

TEST(NumberText, HexOctalBinaryAndWordsAreRefusedNamingTheKey) {
  for (const char* t : {"0x10", "0b1", "0o7", "1_000", "1,000", "", " ", "+", "-", "e3", "inf",
                        "nan", "NaN", "infinity", "0x1p3", "1e", "1e+", "."}) {
    const std::string e = error([&] { realFromText("fps", t, -1e300, 1e300); });
    EXPECT_EQ(e.rfind("fps must be a decimal number, not '", 0), 0u) << t << ": " << e;
  }
}

TEST(NumberText, ExponentAndFractionAreForRealsOnly) {
  EXPECT_EQ(realFromText("x", "1e3", 0, 1e4), 1000.0);
  EXPECT_EQ(realFromText("x", "2.5E-1", 0, 1), 0.25);
  EXPECT_EQ(realFromText("x", ".5", 0, 1), 0.5);
  EXPECT_EQ(realFromText("x", "5.", 0, 10), 5.0);
  EXPECT_EQ(realFromText("x", "7", 0, 10), 7.0);  // an integer is a real
  const std::string e = error([] { wholeFromText("steps", "1e3", 1, 100000); });
  EXPECT_NE(e.find("steps must be a whole number in [1, 100000] written without a fraction or "
                   "exponent, not '1e3'"),
            std::string::npos)
      << e;
  EXPECT_NE(error([] { wholeFromText("trials", "1.5", 1, 10); }), "");
  EXPECT_NE(error([] { wholeFromText("trials", "2.0", 1, 10); }), "");
}

TEST(NumberText, RangesAreClosedAndNamed) {
  EXPECT_EQ(wholeFromText("steps", "1", 1, 5), 1);
  EXPECT_EQ(wholeFromText("steps", "5", 1, 5), 5);
  EXPECT_EQ(error([] { wholeFromText("steps", "-5", 1, 5); }), "steps must be in [1, 5], not '-5'");
  EXPECT_EQ(error([] { wholeFromText("steps", "6", 1, 5); }), "steps must be in [1, 5], not '6'");
  EXPECT_EQ(error([] { unsignedFromText("seed", "-1"); }),
            "seed must be in [0, 18446744073709551615], not '-1'");
  EXPECT_EQ(error([] { unsignedFromText("seed", "18446744073709551616"); }),
            "seed does not fit in 64 bits: '18446744073709551616'");
  EXPECT_EQ(error([] { realFromText("fps", "1e400", 0, 10); }),
            "fps must be a finite number, not '1e400'");
  EXPECT_EQ(error([] { realFromText("fps", "0.05", 0.1, 1000); }),
            "fps must be in [0.1, 1000], not '0.05'");
}

TEST(NumberText, TypedSourcesFollowTheSameRule) {
  // JSON and Python give typed numbers: an integer literal, an unsigned one, a real one
  EXPECT_EQ(wholeNumber("steps", SourceNumber::integer(600), 1, 1000), 600);
  EXPECT_EQ(unsignedNumber("seed", SourceNumber::unsignedInteger(18446744073709551615ull)),
            18446744073709551615ull);
  EXPECT_EQ(error([] { unsignedNumber("seed", SourceNumber::integer(-1)); }),
            "seed must be in [0, 18446744073709551615], not '-1'");
  EXPECT_NE(error([] { wholeNumber("trials", SourceNumber::realNumber(1.5), 1, 10); }), "");
  EXPECT_NE(error([] { wholeNumber("steps", SourceNumber::realNumber(1e20), 1, 10); }), "");
  EXPECT_EQ(error([] { wholeNumber("steps", SourceNumber::integer(-5), 1, 10); }),
            "steps must be in [1, 10], not '-5'");
  EXPECT_EQ(realNumber("x", SourceNumber::integer(-3), -5, 5), -3.0);
  EXPECT_NE(error([] {
              realNumber("x", SourceNumber::realNumber(std::numeric_limits<double>::quiet_NaN()),
                         0, 1);
            }),
            "");
}

// What the experiments' CSV files write: ten significant digits, no trailing zeros, "nan".
TEST(NumberText, SignificantTextKeepsTheGivenDigits) {
  EXPECT_EQ(significantText(12.5), "12.5");
  EXPECT_EQ(significantText(1.0 / 3.0), "0.3333333333");
  EXPECT_EQ(significantText(2.0 / 3.0, 3), "0.667");
  EXPECT_EQ(significantText(1e-5), "1e-05");
  EXPECT_EQ(significantText(30000.0), "30000");
  EXPECT_EQ(significantText(-1.788854382), "-1.788854382");
  EXPECT_EQ(significantText(std::numeric_limits<double>::quiet_NaN()), "nan");
}

}  // namespace
}  // namespace crawler::core
