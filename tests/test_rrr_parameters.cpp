// Parameter validation names the offending field.
#include <catch2/catch.hpp>
#include <limits>

#include "core/rrr_parameters.hpp"

using rrr::RrrParameters;

TEST_CASE("default parameters are valid", "[parameters]") { CHECK_FALSE(rrr::validate(RrrParameters{}).has_value()); }

TEST_CASE("validation rejects non-finite, zero and negative masses, lengths, inertias naming the field",
          "[parameters]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const struct {
    const char* name;
    double RrrParameters::*member;
  } positive[] = {{"m1", &RrrParameters::m1}, {"m2", &RrrParameters::m2}, {"m3", &RrrParameters::m3},
                  {"L1", &RrrParameters::L1}, {"L2", &RrrParameters::L2}, {"L3", &RrrParameters::L3},
                  {"I1", &RrrParameters::I1}, {"I2", &RrrParameters::I2}, {"I3", &RrrParameters::I3}};
  for (const auto& field : positive) {
    for (double bad : {0.0, -1.0, nan, inf}) {
      RrrParameters p;
      p.*field.member = bad;
      const auto err = rrr::validate(p);
      REQUIRE(err.has_value());
      CHECK(err->rfind(std::string(field.name) + " ", 0) == 0);
    }
  }
}

TEST_CASE("validation allows zero gravity and friction but not negative or NaN", "[parameters]") {
  RrrParameters p;
  p.g = 0.0;
  p.b1 = p.b2 = p.b3 = 0.0;
  CHECK_FALSE(rrr::validate(p).has_value());
  p.b2 = -0.1;
  REQUIRE(rrr::validate(p).has_value());
  CHECK(rrr::validate(p)->rfind("b2 ", 0) == 0);
  p = RrrParameters{};
  p.g = std::numeric_limits<double>::quiet_NaN();
  REQUIRE(rrr::validate(p).has_value());
  CHECK(rrr::validate(p)->rfind("g ", 0) == 0);
}
