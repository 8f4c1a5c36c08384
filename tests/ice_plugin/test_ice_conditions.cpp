// Randomly varying ice (MODEL.md section 13): the lognormal fields have the
// stated mean, coefficient of variation and exponential correlation over
// realisations; the radius factors have mean 1 and the stated CoV; the same
// seed gives the same ice; CoV 0 is exactly uniform.
#include "levelice/error.hpp"
#include "levelice/ice/ice_conditions.hpp"
#include "levelice/ice/icebreaking.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

using namespace levelice;
using Catch::Matchers::Contains;

namespace {

struct Moments {
  double mean = 0, var = 0;
};
Moments moments(const std::vector<double>& x) {
  Moments m;
  for (double v : x) m.mean += v;
  m.mean /= static_cast<double>(x.size());
  for (double v : x) m.var += (v - m.mean) * (v - m.mean);
  m.var /= static_cast<double>(x.size() - 1);
  return m;
}
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const Moments ma = moments(a), mb = moments(b);
  double c = 0;
  for (std::size_t i = 0; i < a.size(); ++i) c += (a[i] - ma.mean) * (b[i] - mb.mean);
  c /= static_cast<double>(a.size() - 1);
  return c / std::sqrt(ma.var * mb.var);
}

}  // namespace

TEST_CASE("uniform ice: every factor is exactly 1 and no field is drawn", "[ice][variability]") {
  const IceConditions c(IceVariability{}, 12345);
  CHECK(c.uniform());
  for (double x : {-100.0, 0.0, 37.5, 1e4}) {
    const LocalIce l = c.at(Vec2(x, 0.3 * x));
    CHECK(l.thickness == 1.0);
    CHECK(l.flexural_strength == 1.0);
    CHECK(l.crushing_strength == 1.0);
    CHECK(c.radius_factor(Vec2(x, 1)) == 1.0);
  }
}

TEST_CASE("Gaussian field over realisations: mean 0, variance 1, correlation exp(-r/Lc)",
          "[ice][variability]") {
  // E[g(p) g(p + r)] = exp(-r / Lc) exactly for the spectral representation
  // with wavenumbers drawn from the 2-D spectrum of exp(-r/Lc); with 4000
  // realisations a sample correlation has a standard error of about 0.015.
  const double lc = 40.0;
  const int n = 4000;
  const Vec2 p(123.0, -45.0);
  const Vec2 dir = Vec2(3.0, 4.0) / 5.0;   // isotropic: any direction
  std::vector<double> g0, g1, g3, g10;
  for (int s = 0; s < n; ++s) {
    const GaussianField g(static_cast<std::uint64_t>(s), 1, lc);
    g0.push_back(g(p));
    g1.push_back(g(p + lc * dir));
    g3.push_back(g(p + 3 * lc * dir));
    g10.push_back(g(p + 0.1 * lc * dir));
  }
  const Moments m = moments(g0);
  CHECK(std::abs(m.mean) < 0.06);
  CHECK(m.var == Approx(1.0).margin(0.08));
  CHECK(correlation(g0, g10) == Approx(std::exp(-0.1)).margin(0.05));
  CHECK(correlation(g0, g1) == Approx(std::exp(-1.0)).margin(0.05));
  CHECK(correlation(g0, g3) == Approx(std::exp(-3.0)).margin(0.05));
  // close to Gaussian: 68.3 % within one standard deviation
  int within = 0;
  for (double v : g0) within += std::abs(v) < 1.0;
  CHECK(within / static_cast<double>(n) == Approx(0.6827).margin(0.03));
}

TEST_CASE("lognormal fields have the stated mean and CoV and stay positive", "[ice][variability]") {
  IceVariability v;
  v.thickness = {0.1, 30.0};
  v.flexural_strength = {0.15, 30.0};
  v.crushing_strength = {0.3, 10.0};
  std::vector<double> h, sf, sc;
  for (int s = 0; s < 4000; ++s) {
    const IceConditions c(v, static_cast<std::uint64_t>(s));
    const LocalIce l = c.at(Vec2(10.0, 20.0));
    h.push_back(l.thickness);
    sf.push_back(l.flexural_strength);
    sc.push_back(l.crushing_strength);
  }
  for (auto [x, cov] : {std::pair{&h, 0.1}, std::pair{&sf, 0.15}, std::pair{&sc, 0.3}}) {
    const Moments m = moments(*x);
    CHECK(m.mean == Approx(1.0).margin(3 * cov / std::sqrt(4000.0) + 0.005));
    CHECK(std::sqrt(m.var) / m.mean == Approx(cov).epsilon(0.1));
    for (double val : *x) REQUIRE(val > 0);
  }
  // the three fields of one seed are independent
  CHECK(std::abs(correlation(h, sf)) < 0.06);
  CHECK(std::abs(correlation(h, sc)) < 0.06);
}

TEST_CASE("one realisation varies along a track with the stated correlation length",
          "[ice][variability]") {
  // along 400 Lc of one realisation, the spatial correlation at lag Lc is
  // near exp(-1) (one realisation: a looser tolerance than over seeds)
  const double lc = 25.0;
  const GaussianField g(7, 1, lc);
  std::vector<double> a, b;
  for (double x = 0; x < 400 * lc; x += 0.5 * lc) {
    a.push_back(g(Vec2(x, 0)));
    b.push_back(g(Vec2(x + lc, 0)));
  }
  CHECK(correlation(a, b) == Approx(std::exp(-1.0)).margin(0.12));
  CHECK(moments(a).var == Approx(1.0).margin(0.25));
}

TEST_CASE("the same seed gives the same ice and another seed other ice", "[ice][variability]") {
  IceVariability v;
  v.thickness = {0.2, 50.0};
  v.radius_factor_cov = 0.3;
  const IceConditions a(v, 42), b(v, 42), c(v, 43);
  const Vec2 p(512.25, -3.5);
  CHECK(a.at(p).thickness == b.at(p).thickness);
  CHECK(a.radius_factor(p) == b.radius_factor(p));
  CHECK(a.at(p).thickness != c.at(p).thickness);
  CHECK(a.radius_factor(p) != c.radius_factor(p));
}

TEST_CASE("wedge radius factors: lognormal, mean 1, the stated CoV, independent between places",
          "[ice][variability]") {
  IceVariability v;
  v.radius_factor_cov = 0.3;
  const IceConditions c(v, 9);
  std::vector<double> f, g;
  for (int i = 0; i < 20000; ++i) {
    const Vec2 p(0.1 * i, 0.05 * i);
    f.push_back(c.radius_factor(p));
    g.push_back(c.radius_factor(p + Vec2(0.1, 0)));   // the next wedge over
  }
  const Moments m = moments(f);
  CHECK(m.mean == Approx(1.0).margin(0.01));
  CHECK(std::sqrt(m.var) == Approx(0.3).epsilon(0.05));
  CHECK(std::abs(correlation(f, g)) < 0.03);
  // the median of a lognormal with mean 1 is exp(-s^2/2), s^2 = ln(1 + CoV^2)
  std::vector<double> sorted = f;
  std::nth_element(sorted.begin(), sorted.begin() + 10000, sorted.end());
  CHECK(sorted[10000] == Approx(std::exp(-0.5 * std::log1p(0.09))).epsilon(0.01));
}

namespace {
// a 6 m x 2 m box waterline, 45 deg all round, bow at x = 1
Hull box_hull_45() {
  const double slope = 45.0 * std::numbers::pi / 180.0;
  return Hull::make({{-5, -1}, {1, -1}, {1, 1}, {-5, 1}, {-5, -1}}, {slope, slope, slope, slope, slope}, "test",
                    "hull.waterline");
}
}  // namespace

TEST_CASE("a zone's bending load and area use the local ice", "[ice][variability]") {
  // Pf = Cf (theta/pi)^2 sigma_f h^2 (Eq. 10) with the local sigma_f and h
  IceProperties ice;
  ice.thickness = 0.6;
  ice.variability.thickness = {0.3, 20.0};
  ice.variability.flexural_strength = {0.3, 20.0};
  const Hull hull = box_hull_45();
  const IceModel model = IceModel::make(ice, WaterProperties{}, 5);
  std::vector<Vec2> pts;
  for (int i = 0; i <= 200; ++i) pts.emplace_back(0.9, 5.0 - 0.05 * i);
  const IceEdge edge(pts, 0.05);   // ice at x > 0.9: 10 cm inside the hull's front
  const Pose2 pose{0, 0, 0};
  const ContactSet cs = find_contacts(edge, hull, pose);
  REQUIRE(cs.zones.size() == 1);
  const IceLoads loads = evaluate_icebreaking(model, hull, edge, cs, pose, Twist2{1.0, 0, 0});
  const ZoneLoad& z = loads.zones[0];
  // at the middle of the contact path: it runs along x = 0.9 from y = 1 to
  // y = -1 (the hull's sides), so its middle is (0.9, 0)
  REQUIRE(cs.zones[0].path_B.front().y() == Approx(1.0));
  REQUIRE(cs.zones[0].path_B.back().y() == Approx(-1.0));
  const LocalIce l = model.conditions.at(Vec2(0.9, 0.0));
  CHECK(l.thickness != Approx(1.0).margin(1e-3));
  CHECK(z.thickness == Approx(0.6 * l.thickness).epsilon(1e-9));
  IceProperties local = ice;
  local.thickness *= l.thickness;
  local.flexural_strength *= l.flexural_strength;
  CHECK(z.failure_load == Approx(bending_failure_load(local, z.opening_angle)).epsilon(1e-8));
  // the same zone in uniform ice: the mean values
  ice.variability = IceVariability{};
  const IceLoads mean = evaluate_icebreaking(IceModel::make(ice, WaterProperties{}, 5), hull, edge, cs,
                                             pose, Twist2{1.0, 0, 0});
  CHECK(mean.zones[0].failure_load == Approx(bending_failure_load(ice, mean.zones[0].opening_angle)));
}

TEST_CASE("in varying ice a zone's force does not jump as nodes enter and leave it", "[ice][variability]") {
  // decision 23: the local ice is taken where the contact path's length is
  // halved, which moves continuously; the middle node jumped by a node
  // spacing.  A box hull (sides at y = +-1, 45 deg) 10 cm into a straight
  // edge along x = 0.9 sways by 0.2 m in 2000 steps: four nodes enter at
  // one side and four leave at the other, the contact stays 2 m long and
  // its area constant, so the surge force changes only with the crushing
  // strength (CoV 0.3, correlation length 1 m) where it is sampled.
  IceProperties ice;
  ice.thickness = 0.6;
  ice.variability.crushing_strength = {0.3, 1.0};
  const Hull hull = box_hull_45();
  const IceModel model = IceModel::make(ice, WaterProperties{}, 11);
  std::vector<Vec2> pts;
  for (int i = 0; i <= 200; ++i) pts.emplace_back(0.9, 5.0 - 0.05 * i);
  const IceEdge edge(pts, 0.05);
  double largest_step = 0, smallest = 1e300, largest = 0;
  double previous = 0;
  for (int k = 0; k <= 2000; ++k) {
    const Pose2 pose{0, 0.01 + 1e-4 * k, 0};
    const ContactSet cs = find_contacts(edge, hull, pose);
    REQUIRE(cs.zones.size() == 1);
    const double f = -evaluate_icebreaking(model, hull, edge, cs, pose, Twist2{1.0, 0, 0}).tau(0);
    if (k > 0) largest_step = std::max(largest_step, std::abs(f - previous));
    smallest = std::min(smallest, f);
    largest = std::max(largest, f);
    previous = f;
  }
  // the force varies along the sway by the field (a sizeable change in all),
  // never by more than 0.5 % of it in one 0.1 mm step
  CHECK(largest / smallest > 1.02);
  CHECK(largest_step < 5e-3 * smallest);
}

TEST_CASE("bad variability values are refused naming the key", "[ice][variability][bad-input]") {
  IceVariability v;
  v.thickness.cov = -0.1;
  CHECK_THROWS_WITH(v.validate("x.toml"), Contains("ice.thickness_cov") && Contains("[0, 1.5]"));
  v = IceVariability{};
  v.flexural_strength.correlation_length = 0;
  CHECK_THROWS_WITH(v.validate("x.toml"), Contains("ice.flexural_strength_correlation_length") &&
                                              Contains("> 0"));
  v = IceVariability{};
  v.radius_factor_cov = 2;
  CHECK_THROWS_WITH(v.validate("x.toml"), Contains("ice.radius_factor_cov"));
}
