// Quantities with units: every dimension, wrong units, bad numbers, exact round trips.

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "config/units.hpp"

namespace gouge::config {
namespace {

std::string error_of(std::string_view text, Dimension dimension, bool allow_infinity = false) {
  try {
    parse_quantity(text, dimension, allow_infinity);
  } catch (const UnitError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(Units, LengthsAreExactlyTheLiterals) {
  EXPECT_EQ(parse_quantity("90 um", Dimension::length), 90e-6);
  EXPECT_EQ(parse_quantity("90 \xC2\xB5m", Dimension::length), 90e-6);  // micro sign
  EXPECT_EQ(parse_quantity("90 \xCE\xBCm", Dimension::length), 90e-6);  // Greek mu
  EXPECT_EQ(parse_quantity("150um", Dimension::length), 150e-6);
  EXPECT_EQ(parse_quantity("250 um", Dimension::length), 250e-6);
  EXPECT_EQ(parse_quantity("0.8 mm", Dimension::length), 0.8e-3);
  EXPECT_EQ(parse_quantity("11 mm", Dimension::length), 11e-3);
  EXPECT_EQ(parse_quantity("2 cm", Dimension::length), 2e-2);
  EXPECT_EQ(parse_quantity("500 nm", Dimension::length), 500e-9);
  EXPECT_EQ(parse_quantity("1.5e-3 m", Dimension::length), 1.5e-3);
  EXPECT_EQ(parse_quantity("9e-5", Dimension::length), 9e-5);  // a plain number is SI
  EXPECT_EQ(parse_quantity("  +90   um ", Dimension::length), 90e-6);
  EXPECT_EQ(parse_quantity("-90 um", Dimension::length), -90e-6);  // ranges are validation's
}

TEST(Units, Times) {
  EXPECT_EQ(parse_quantity("0.75 s", Dimension::time), 0.75);
  EXPECT_EQ(parse_quantity("1e-8 s", Dimension::time), 1e-8);
  EXPECT_EQ(parse_quantity("1e-8s", Dimension::time), 1e-8);
  EXPECT_EQ(parse_quantity("10 ns", Dimension::time), 10e-9);
  EXPECT_EQ(parse_quantity("5 ms", Dimension::time), 5e-3);
  EXPECT_EQ(parse_quantity("3 us", Dimension::time), 3e-6);
}

TEST(Units, Stresses) {
  EXPECT_EQ(parse_quantity("10 MPa", Dimension::stress), 10e6);
  EXPECT_EQ(parse_quantity("65 GPa", Dimension::stress), 65e9);
  EXPECT_EQ(parse_quantity("100 kPa", Dimension::stress), 100e3);
  EXPECT_EQ(parse_quantity("5 Pa", Dimension::stress), 5.0);
  EXPECT_EQ(parse_quantity("inf", Dimension::stress, true),
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(parse_quantity("inf MPa", Dimension::stress, true),
            std::numeric_limits<double>::infinity());
}

TEST(Units, VelocitiesDensitiesMasses) {
  EXPECT_EQ(parse_quantity("12 mm/s", Dimension::velocity), 12e-3);
  EXPECT_EQ(parse_quantity("5 m/s", Dimension::velocity), 5.0);
  EXPECT_EQ(parse_quantity("1 cm/s", Dimension::velocity), 1e-2);
  EXPECT_EQ(parse_quantity("2900 kg/m^3", Dimension::density), 2900.0);
  EXPECT_EQ(parse_quantity("2900 kg/m3", Dimension::density), 2900.0);
  EXPECT_EQ(parse_quantity("2900 kg/m\xC2\xB3", Dimension::density), 2900.0);
  EXPECT_EQ(parse_quantity("2.9 g/cm^3", Dimension::density), 2900.0);
  EXPECT_EQ(parse_quantity("1.87 mg", Dimension::mass), 1.87e-6);
  EXPECT_EQ(parse_quantity("3 kg", Dimension::mass), 3.0);
}

TEST(Units, WrongDimensionNamesWhatIsExpected) {
  EXPECT_EQ(error_of("12 mm/s", Dimension::stress),
            "expected a stress (Pa, kPa, MPa, GPa); 'mm/s' is a velocity");
  EXPECT_NE(error_of("10 MPa", Dimension::length).find("expected a length (m, cm, mm, um, nm)"),
            std::string::npos);
  EXPECT_NE(error_of("1 s", Dimension::velocity).find("expected a velocity"), std::string::npos);
  EXPECT_NE(error_of("5 um", Dimension::time).find("'um' is a length"), std::string::npos);
  EXPECT_NE(error_of("2900 kg", Dimension::density).find("'kg' is a mass"), std::string::npos);
}

TEST(Units, UnknownUnits) {
  EXPECT_EQ(error_of("10 furlongs", Dimension::length),
            "unknown unit 'furlongs'; expected a length (m, cm, mm, um, nm)");
  EXPECT_NE(error_of("10 mpa", Dimension::stress).find("did you mean 'MPa'?"), std::string::npos);
  EXPECT_NE(error_of("10 MPa!", Dimension::stress).find("unknown unit 'MPa!'"), std::string::npos);
}

TEST(Units, BadNumbers) {
  EXPECT_NE(error_of("abc MPa", Dimension::stress).find("no number"), std::string::npos);
  EXPECT_NE(error_of("MPa", Dimension::stress).find("no number"), std::string::npos);
  EXPECT_NE(error_of("", Dimension::stress).find("empty"), std::string::npos);
  EXPECT_NE(error_of("--5 MPa", Dimension::stress).find("no number"), std::string::npos);
  EXPECT_NE(error_of("1.2.3 MPa", Dimension::stress).find("unknown unit"), std::string::npos);
  EXPECT_NE(error_of("1e999 Pa", Dimension::stress).find("out of range"), std::string::npos);
  EXPECT_NE(error_of("nan Pa", Dimension::stress).find("nan"), std::string::npos);
  EXPECT_NE(error_of("inf Pa", Dimension::stress).find("finite"), std::string::npos);
  EXPECT_NE(error_of("inf", Dimension::length).find("finite"), std::string::npos);
}

TEST(Units, FormatWritesTheShortestExactText) {
  EXPECT_EQ(format_quantity(90e-6, Dimension::length, "um"), "90 um");
  EXPECT_EQ(format_quantity(11e-3, Dimension::length, "mm"), "11 mm");
  EXPECT_EQ(format_quantity(0.8e-3, Dimension::length, "mm"), "0.8 mm");
  EXPECT_EQ(format_quantity(10e6, Dimension::stress, "MPa"), "10 MPa");
  EXPECT_EQ(format_quantity(12e-3, Dimension::velocity, "mm/s"), "12 mm/s");
  EXPECT_EQ(format_quantity(1e-8, Dimension::time, "s"), "1e-8 s");
  EXPECT_EQ(format_quantity(1.5e-8, Dimension::time, "s"), "1.5e-8 s");
  EXPECT_EQ(format_quantity(2900.0, Dimension::density, "kg/m^3"), "2900 kg/m^3");
  EXPECT_EQ(format_quantity(std::numeric_limits<double>::infinity(), Dimension::stress, "MPa"),
            "inf");
  EXPECT_EQ(describe_quantity(1.0293375271542006e-08, Dimension::time, "s"), "1.029e-8 s");
}

// Any double, written in any unit of its dimension, reads back as the same double.
TEST(Units, FormatRoundTripsEveryValue) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> exponent(-10.0, 10.0);
  for (Dimension dimension : {Dimension::length, Dimension::time, Dimension::stress,
                              Dimension::velocity, Dimension::density, Dimension::mass}) {
    for (const Unit& unit : units_of(dimension)) {
      for (int n = 0; n < 300; ++n) {
        const double value = std::pow(10.0, exponent(random));
        const std::string text = format_quantity(value, dimension, unit.name);
        ASSERT_EQ(parse_quantity(text, dimension), value) << text;
      }
    }
  }
}

}  // namespace
}  // namespace gouge::config
