// Units at the boundary: every accepted unit converts to SI, and every wrong input is refused with a
// message that names the key and the value.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/units.hpp"

namespace {
using scribesph::InputError;
using scribesph::units::Dimension;
using scribesph::units::parse;

TEST(Units, PlainNumberIsSI) {
  EXPECT_DOUBLE_EQ(parse("20", Dimension::speed, "tool.speed"), 20.0);
  EXPECT_DOUBLE_EQ(parse(" 1e-6 ", Dimension::length, "k"), 1e-6);
  EXPECT_DOUBLE_EQ(parse("-3.5", Dimension::dimensionless, "k"), -3.5);
}

TEST(Units, ConvertsEveryFamily) {
  EXPECT_DOUBLE_EQ(parse("1 um", Dimension::length, "k"), 1e-6);
  EXPECT_DOUBLE_EQ(parse("1µm", Dimension::length, "k"), 1e-6);
  EXPECT_DOUBLE_EQ(parse("2.5 mm", Dimension::length, "k"), 2.5e-3);
  EXPECT_DOUBLE_EQ(parse("500 nm", Dimension::length, "k"), 5e-7);
  EXPECT_DOUBLE_EQ(parse("3 us", Dimension::time, "k"), 3e-6);
  EXPECT_DOUBLE_EQ(parse("3 µs", Dimension::time, "k"), 3e-6);
  EXPECT_DOUBLE_EQ(parse("4 ns", Dimension::time, "k"), 4e-9);
  EXPECT_DOUBLE_EQ(parse("2 ms", Dimension::time, "k"), 2e-3);
  EXPECT_DOUBLE_EQ(parse("20 m/s", Dimension::speed, "k"), 20.0);
  EXPECT_DOUBLE_EQ(parse("600 m/min", Dimension::speed, "k"), 10.0);
  EXPECT_DOUBLE_EQ(parse("5 mm/s", Dimension::speed, "k"), 5e-3);
  EXPECT_DOUBLE_EQ(parse("170 GPa", Dimension::pressure, "k"), 170e9);
  EXPECT_DOUBLE_EQ(parse("750 MPa", Dimension::pressure, "k"), 750e6);
  EXPECT_DOUBLE_EQ(parse("3 kPa", Dimension::pressure, "k"), 3e3);
  EXPECT_DOUBLE_EQ(parse("3.163 g/cm^3", Dimension::density, "k"), 3163.0);
  EXPECT_DOUBLE_EQ(parse("3163 kg/m^3", Dimension::density, "k"), 3163.0);
  EXPECT_DOUBLE_EQ(parse("1e4 1/s", Dimension::rate, "k"), 1e4);
  EXPECT_DOUBLE_EQ(parse("100 MHz", Dimension::frequency, "k"), 1e8);
  EXPECT_DOUBLE_EQ(parse("1 kHz", Dimension::frequency, "k"), 1e3);
  EXPECT_DOUBLE_EQ(parse("180 deg", Dimension::angle, "k"), 3.14159265358979323846);
  EXPECT_DOUBLE_EQ(parse("0.5 rad", Dimension::angle, "k"), 0.5);
}

std::string message_of(const char* text, Dimension d) {
  try {
    parse(text, d, "tool.speed");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Sub-units round correctly: "40 um" is the double nearest to 4e-5, not 40 * 1e-6.
TEST(Units, SubUnitsRoundToNearest) {
  EXPECT_EQ(parse("40 um", Dimension::length, "k"), 4e-5);
  EXPECT_EQ(parse("3 us", Dimension::time, "k"), 3e-6);
  EXPECT_EQ(parse("15 um", Dimension::length, "k"), 15e-6);
  EXPECT_EQ(parse("120 m/min", Dimension::speed, "k"), 2.0);
}

TEST(Units, WrongDimensionNamesKeyAndValue) {
  const std::string m = message_of("20 GPa", Dimension::speed);
  EXPECT_NE(m.find("tool.speed"), std::string::npos) << m;
  EXPECT_NE(m.find("20 GPa"), std::string::npos) << m;
  EXPECT_NE(m.find("pressure"), std::string::npos) << m;
  EXPECT_NE(m.find("speed"), std::string::npos) << m;
}

TEST(Units, UnknownUnitAndGarbageRefused) {
  EXPECT_NE(message_of("20 furlongs", Dimension::speed).find("unknown unit 'furlongs'"), std::string::npos);
  EXPECT_NE(message_of("fast", Dimension::speed).find("tool.speed"), std::string::npos);
  EXPECT_NE(message_of("", Dimension::speed).find("tool.speed"), std::string::npos);
  EXPECT_NE(message_of("nan m/s", Dimension::speed).find("tool.speed"), std::string::npos);
  // Unit symbols are case-sensitive: milli-pascal is not mega-pascal.
  EXPECT_NE(message_of("1 mpa", Dimension::pressure).find("unknown unit"), std::string::npos);
}

}  // namespace
