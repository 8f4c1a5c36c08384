// Closed forms of the paper's Section 2: Eq. 1, 2, 10.
#include "levelice/error.hpp"
#include "levelice/ice/properties.hpp"

#include <catch2/catch.hpp>
#include <numbers>

using namespace levelice;
using Catch::Matchers::Contains;

TEST_CASE("characteristic length is 10.206 m at h = 0.6 m with Table 1", "[ice][eq2]") {
  IceProperties ice;  // Table 1 defaults
  ice.thickness = 0.6;
  // E h^3 = 5.4e9 * 0.216 = 1.1664e9; 12 (1 - 0.33^2) 1025 9.81 = 107522.4..;
  // (1.1664e9 / 107522.4)^(1/4) = 10.20556 m
  CHECK(characteristic_length(ice, WaterProperties{}) == Approx(10.205557574583802).epsilon(1e-12));
  // l scales as h^(3/4)
  ice.thickness = 1.2;
  CHECK(characteristic_length(ice, WaterProperties{}) ==
        Approx(10.205557574583802 * std::pow(2.0, 0.75)).epsilon(1e-12));
}

TEST_CASE("bending failure load is 613.8 kN at theta = pi and 153.45 kN at pi/2", "[ice][eq10]") {
  IceProperties ice;
  ice.thickness = 0.6;
  // Cf sigma_f h^2 = 3.1 * 0.55e6 * 0.36 = 613800 N
  CHECK(bending_failure_load(ice, std::numbers::pi) == Approx(613800.0).epsilon(1e-12));
  CHECK(bending_failure_load(ice, std::numbers::pi / 2) == Approx(153450.0).epsilon(1e-12));
  // clamped to [min_opening_angle, pi]
  CHECK(bending_failure_load(ice, 1.5 * std::numbers::pi) == Approx(613800.0));
  CHECK(bending_failure_load(ice, 0.01) ==
        Approx(613800.0 * std::pow(ice.min_opening_angle / std::numbers::pi, 2)));
}

TEST_CASE("icebreaking radius follows Eq. 1 and shrinks with impact speed", "[ice][eq1]") {
  IceProperties ice;
  ice.radius_cl = 0.3;
  ice.radius_cv = -0.1;
  const double l = 10.0;
  CHECK(icebreaking_radius(ice, l, 0.0) == Approx(3.0));
  CHECK(icebreaking_radius(ice, l, 2.0) == Approx(3.0 * 0.8));   // 0.3*10*(1 - 0.2)
  // floor at min_radius_fraction when Cv vn -> -1
  CHECK(icebreaking_radius(ice, l, 50.0) == Approx(3.0 * ice.min_radius_fraction));
}

TEST_CASE("ice properties are validated with the key named", "[ice][validation]") {
  auto bad = [](auto mutate, const char* key) {
    IceProperties ice;
    mutate(ice);
    REQUIRE_THROWS_WITH(ice.validate("scene.toml"), Contains(key) && Contains("scene.toml"));
  };
  bad([](IceProperties& i) { i.thickness = 0; }, "ice.thickness");
  bad([](IceProperties& i) { i.thickness = -0.5; }, "ice.thickness");
  bad([](IceProperties& i) { i.crushing_strength = -1; }, "ice.crushing_strength");
  bad([](IceProperties& i) { i.flexural_strength = 0; }, "ice.flexural_strength");
  bad([](IceProperties& i) { i.radius_cv = 0.1; }, "ice.radius_cv");
  bad([](IceProperties& i) { i.friction = 1.5; }, "ice.friction");
  bad([](IceProperties& i) { i.poisson_ratio = 0.5; }, "ice.poisson_ratio");
  bad([](IceProperties& i) { i.youngs_modulus = std::nan(""); }, "ice.youngs_modulus");
  IceProperties ok;
  CHECK_NOTHROW(ok.validate("x"));
  WaterProperties w;
  w.density = 0;
  REQUIRE_THROWS_WITH(w.validate("x"), Contains("water.density"));
}
