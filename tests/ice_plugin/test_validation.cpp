// write_number (ice_plugin/src/validation.cpp) against std::to_chars, the
// exact code it replaces in the recorder: the same bytes for every double
// tried (issue 20: speed without changing results).  Its own conversion
// covers [2^-48, 2^52); the rest goes to std::to_chars, and is tried too.
#include "levelice/validation.hpp"

#include <catch2/catch.hpp>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

using namespace levelice;

namespace {

// the number of doubles whose bytes differ (the first few are reported)
struct Compare {
  long tried = 0, differ = 0;
  void operator()(double v) {
    ++tried;
    char a[40], b[40];
    const char* ea = write_number(a, v);
    const std::string sa(a, static_cast<std::size_t>(ea - a));
    const char* eb = std::to_chars(b, b + 32, v).ptr;
    const std::string sb(b, static_cast<std::size_t>(eb - b));
    if (sa != sb) {
      if (++differ <= 10)
        UNSCOPED_INFO("bits " << std::bit_cast<std::uint64_t>(v) << ": write_number " << sa
                              << ", std::to_chars " << sb);
    }
  }
  // v and its neighbours, both signs
  void around(double v, int k = 2) {
    double lo = v, hi = v;
    (*this)(v);
    (*this)(-v);
    for (int i = 0; i < k; ++i) {
      lo = std::nextafter(lo, -std::numeric_limits<double>::infinity());
      hi = std::nextafter(hi, std::numeric_limits<double>::infinity());
      (*this)(lo);
      (*this)(hi);
    }
  }
};

double from_bits(std::uint64_t b) { return std::bit_cast<double>(b); }

}  // namespace

TEST_CASE("write_number: the bytes of std::to_chars", "[validation][fast_paths]") {
  Compare c;
  std::mt19937_64 rng(20);
  SECTION("special values and the edges of the fast range") {
    for (double v : {0.0, -0.0, 1.0, 0.5, 0.1, 0.2, 0.3, 1e-5, 1e-4, 1e-3, 0.01, 123.456, 1e5, 1e6, 1.2e6,
                     1e15, 1e16, 1e17, 1e21, 1e22, 1e23, 4503599627370496.0, 9007199254740992.0,
                     std::numeric_limits<double>::min(), std::numeric_limits<double>::denorm_min(),
                     std::numeric_limits<double>::max(), std::numeric_limits<double>::epsilon(),
                     std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()})
      c.around(v, 3);
    // every power of two from the subnormals to the top (the interval's
    // lower half is narrower there), and the significands next to them
    for (int e = -1074; e <= 1023; ++e) c.around(std::ldexp(1.0, e), 3);
    // the biased exponents at the fast range's ends, whole binades sampled
    for (int biased : {974, 975, 976, 1023, 1073, 1074, 1075, 1076}) {
      for (int i = 0; i < 20000; ++i)
        c((from_bits((static_cast<std::uint64_t>(biased) << 52) | (rng() >> 12))));
    }
  }
  SECTION("random bit patterns") {
    for (int i = 0; i < 300000; ++i) c(from_bits(rng()));
  }
  SECTION("random significands in every binade of the fast range and next to it") {
    for (int biased = 960; biased <= 1090; ++biased)
      for (int i = 0; i < 4000; ++i) c(from_bits((static_cast<std::uint64_t>(biased) << 52) | (rng() >> 12)));
  }
  SECTION("short decimals and their neighbours (exact bounds, ties, carries)") {
    // d 10^k for d of 1 to 17 digits: the doubles nearest to them are
    // where the interval's bounds or a tie can be hit exactly
    std::uniform_int_distribution<int> ndig(1, 17), kexp(-25, 20);
    for (int i = 0; i < 100000; ++i) {
      const int n = ndig(rng);
      std::uint64_t d = rng() % 100000000000000000ULL;
      std::uint64_t p = 1;
      for (int q = 0; q < n; ++q) p *= 10;
      d %= p;
      char text[64];
      std::snprintf(text, sizeof text, "%llue%d", static_cast<unsigned long long>(d), kexp(rng));
      c.around(std::strtod(text, nullptr), 1);
    }
    // k + 1/2^q: exact binary fractions, whose shortest form is long
    for (int q = 1; q <= 52; ++q)
      for (int i = 0; i < 200; ++i) c.around(static_cast<double>(rng() % 100000) + std::ldexp(1.0, -q), 1);
    // 9.999..., 0.0999...: rounding up carries into a new digit
    for (int n = 1; n <= 17; ++n)
      for (int k = -20; k <= 16; ++k) {
        char text[64];
        std::snprintf(text, sizeof text, "%.*fe%d", n, 9.99999999999999999, k);
        c.around(std::strtod(text, nullptr), 2);
      }
  }
  SECTION("whole numbers and the time series' magnitudes") {
    for (long i = 0; i < 200000; ++i) c.around(static_cast<double>(i), 0);
    for (long i = 0; i < 100000; ++i) c(static_cast<double>(rng() >> 11));   // below 2^53
    std::uniform_real_distribution<double> u(-1.0, 1.0), lg(-16.0, 8.0);
    for (int i = 0; i < 300000; ++i) c(u(rng) * std::pow(10.0, lg(rng)));
    for (int i = 0; i < 5000; ++i) c(i * 0.005);   // the times of a run at dt = 5 ms
  }
  INFO(c.tried << " doubles tried");
  CHECK(c.differ == 0);
  CHECK(c.tried > 1000);
}
