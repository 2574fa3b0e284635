// report::num and report::complex: significant digits, and an imaginary part below the printed
// precision of |c| printed as a real number.
#include "motobalance/report/format.hpp"

#include <gtest/gtest.h>

namespace motobalance::report {
namespace {

TEST(FormatComplex, BothPartsAtThePrecisionAsked) {
  EXPECT_EQ(complex(Complex(-9.67549, 0.141414), 5), "-9.6755 + 0.14141i");
  EXPECT_EQ(complex(Complex(-9.67549, -0.141414), 5), "-9.6755 - 0.14141i");
  EXPECT_EQ(complex(Complex(2.5, 0.0), 5), "2.5");
}

// A double pole 0.9065 that rounding split into a complex pair prints as the real pole it is at
// 4 digits; at 6 digits its imaginary part shows.
TEST(FormatComplex, AnImaginaryPartBelowThePrintedPrecisionIsNotPrinted) {
  EXPECT_EQ(complex(Complex(0.9065199, 5.51e-05), 4), "0.9065");
  EXPECT_EQ(complex(Complex(0.9065199, -5.51e-05), 4), "0.9065");
  EXPECT_EQ(complex(Complex(0.9065199, 5.51e-05), 6), "0.90652 + 5.51e-05i");
  // Half a unit in the 5th digit of |c| = 100 is 5e-3: 6e-3 shows, 4e-3 does not.
  EXPECT_EQ(complex(Complex(-100.0, 6e-3), 5), "-100 + 0.006i");
  EXPECT_EQ(complex(Complex(-100.0, 4e-3), 5), "-100");
  // A real part near zero is kept: it tells how close to the axis an oscillatory pole is.
  EXPECT_EQ(complex(Complex(-1.7e-15, 65.279), 5), "-1.7e-15 + 65.279i");
}

}  // namespace
}  // namespace motobalance::report
