// Seconds <-> int64 nanoseconds: the unchecked conversion is defined for every double, the
// checked one refuses what does not fit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gpeio/core/types.h"

namespace gpeio {
namespace {

constexpr Timestamp kMax = std::numeric_limits<Timestamp>::max();
constexpr Timestamp kMin = std::numeric_limits<Timestamp>::min();

TEST(Time, FromSecondsRoundsToTheNearestNanosecond) {
  EXPECT_EQ(fromSeconds(1.5), 1'500'000'000);
  EXPECT_EQ(fromSeconds(-0.25), -250'000'000);
  EXPECT_EQ(fromSeconds(1e-9 * 0.6), 1);
  EXPECT_EQ(fromSeconds(-1e-9 * 0.6), -1);
}

TEST(Time, FromSecondsSaturatesBeyondTheInt64Range) {
  EXPECT_EQ(fromSeconds(1e10), kMax);
  EXPECT_EQ(fromSeconds(std::numeric_limits<double>::infinity()), kMax);
  EXPECT_EQ(fromSeconds(1e308), kMax);
  EXPECT_EQ(fromSeconds(-1e10), kMin);
  EXPECT_EQ(fromSeconds(-std::numeric_limits<double>::infinity()), kMin);
  EXPECT_EQ(fromSeconds(std::nan("")), 0);
  EXPECT_EQ(fromSeconds(9.2e9), 9'200'000'000'000'000'000);
}

TEST(Time, FromSecondsCheckedRefusesNonFiniteAndOutOfRangeNamingTheValue) {
  EXPECT_EQ(fromSecondsChecked(2.0, "--duration"), 2'000'000'000);
  for (double bad : {1e10, -1e10, std::numeric_limits<double>::infinity(), std::nan("")}) {
    try {
      fromSecondsChecked(bad, "--duration");
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("--duration"), std::string::npos) << m;
      EXPECT_NE(m.find("9.2e9"), std::string::npos) << m;
    }
  }
}

}  // namespace
}  // namespace gpeio
