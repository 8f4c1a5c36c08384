// Welch power spectrum: Parseval, peak location, flat white-noise level.
#include "cli/spectrum.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

using levelice::cli::welch_psd;

TEST_CASE("a sine's spectrum peaks at its frequency and integrates to A^2/2", "[spectrum]") {
  const double fs = 200, f0 = 2.0, A = 3.0;
  std::vector<double> x(20000);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = 7.0 + A * std::sin(2 * std::numbers::pi * f0 * static_cast<double>(i) / fs);
  const auto s = welch_psd(x, fs, 2000);
  CHECK(s.df == Approx(0.1));
  CHECK(s.segments == 19);  // (20000 - 2000) / 1000 + 1
  CHECK(s.peak_frequency(0.05) == Approx(f0));
  CHECK(s.band_power(0, INFINITY) == Approx(A * A / 2).epsilon(0.01));
  // the mean (7) is removed: nothing at DC, nothing below 1 Hz
  CHECK(s.band_power(0, 1.0) < 1e-6 * A * A);
  CHECK(s.frequency.back() == Approx(fs / 2));
}

TEST_CASE("white noise has a flat one-sided density 2 sigma^2 / fs", "[spectrum]") {
  const double fs = 100, sigma = 2.0;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n(0.0, sigma);
  std::vector<double> x(200000);
  for (double& v : x) v = n(rng);
  const auto s = welch_psd(x, fs, 1000);
  CHECK(s.band_power(0, INFINITY) == Approx(sigma * sigma).epsilon(0.02));
  // the band 10..40 Hz holds 30/50 of the variance
  CHECK(s.band_power(10, 40) == Approx(sigma * sigma * 30.0 / 50.0).epsilon(0.03));
  double mean_level = 0;
  int count = 0;
  for (std::size_t k = 0; k < s.psd.size(); ++k)
    if (s.frequency[k] > 5 && s.frequency[k] < 45) {
      mean_level += s.psd[k];
      ++count;
    }
  CHECK(mean_level / count == Approx(2 * sigma * sigma / fs).epsilon(0.03));
}

TEST_CASE("a spectrum needs enough samples", "[spectrum]") {
  CHECK_THROWS_WITH(welch_psd(std::vector<double>(5, 1.0), 10, 4), Catch::Contains("at least 16 samples"));
}
