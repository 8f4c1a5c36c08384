#include "levelice/validation.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace levelice {

namespace {

__extension__ typedef unsigned __int128 u128;   // (GCC, Clang)

// 5^0 .. 5^32, exactly
constexpr std::array<u128, 33> kPow5 = [] {
  std::array<u128, 33> p{};
  p[0] = 1;
  for (std::size_t i = 1; i < p.size(); ++i) p[i] = p[i - 1] * 5;
  return p;
}();

constexpr char kDigits2[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

constexpr std::array<std::uint64_t, 20> kPow10 = [] {
  std::array<std::uint64_t, 20> p{};
  p[0] = 1;
  for (std::size_t i = 1; i < p.size(); ++i) p[i] = p[i - 1] * 10;
  return p;
}();

// the number of decimal digits of v (1 for 0)
int decimal_length(std::uint64_t v) {
  // floor(log10(2^bits)), then one more when v reaches the next power of 10
  const int t = ((64 - std::countl_zero(v | 1)) * 1233) >> 12;
  return t + 1 - (v < kPow10[static_cast<std::size_t>(t)]);
}

// two digits of x < 100 at q
inline void put2(char* q, std::uint32_t x) { std::memcpy(q, kDigits2 + 2 * x, 2); }

// the 8 digits of x < 10^8 at q (leading zeros included)
inline void put8(char* q, std::uint32_t x) {
  const std::uint32_t a = x / 10000, b = x % 10000;
  put2(q, a / 100);
  put2(q + 2, a % 100);
  put2(q + 4, b / 100);
  put2(q + 6, b % 100);
}

// the n decimal digits of v (exactly n, n >= 1) at p
void put_digits(char* p, std::uint64_t v, int n) {
  char* q = p + n;
  while (v >= 100000000) {
    q -= 8;
    put8(q, static_cast<std::uint32_t>(v % 100000000));
    v /= 100000000;
  }
  auto w = static_cast<std::uint32_t>(v);
  while (w >= 100) {
    q -= 2;
    put2(q, w % 100);
    w /= 100;
  }
  if (w >= 10) put2(q - 2, w);
  else *--q = static_cast<char>('0' + w);
}

// The shortest decimal d 10^k in v's rounding interval (the reals that read
// back to v: half an ulp either side, bounds included when v's significand
// is even), the nearest to v among those of its length, ties to even.  For
// v = m 2^e with e in [-100, -1] (m the 53-bit significand): the interval's
// bounds and v itself, 2^(e-2) (4m - 2 or 4m - 1, 4m, 4m + 2), are scaled
// by 10^j >= 2^(2-e) (finer than a quarter ulp) as M 5^j / 2^(2-e-j),
// exactly in 128 bits (M < 2^55, 5^j < 2^73), with the remainders; then
// digits are dropped while the interval still holds a number of fewer
// digits, tracking the dropped digits of v for the rounding.
bool shortest_digits(double v, std::uint64_t& digits, int& exponent) {
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
  const std::uint64_t frac = bits & ((std::uint64_t{1} << 52) - 1);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  const int e = biased - 1075;
  if (biased == 0 || e < -100 || e > -1) return false;
  const std::uint64_t m = frac | (std::uint64_t{1} << 52);
  const bool even = (m & 1) == 0;
  const std::uint64_t mv = 4 * m, mp = mv + 2, mm = mv - (frac != 0 || biased <= 1 ? 2 : 1);
  const int s = 2 - e;                       // the scale is 2^-s
  const int j = ((s * 78913) >> 18) + 1;     // ceil(s log10 2): 10^j > 2^s
  const int sh = s - j;                      // 10^j / 2^s = 5^j / 2^sh
  const u128 p5 = kPow5[static_cast<std::size_t>(j)];
  const u128 mask = (u128{1} << sh) - 1;
  const u128 A = mm * p5, B = mp * p5, C = mv * p5;
  std::uint64_t vm = static_cast<std::uint64_t>(A >> sh);
  std::uint64_t vp = static_cast<std::uint64_t>(B >> sh);
  std::uint64_t vr = static_cast<std::uint64_t>(C >> sh);
  bool vm_tz = even && (A & mask) == 0;      // vm is the bound itself, and allowed
  if (!even && (B & mask) == 0) --vp;        // the upper bound itself is not allowed
  // v's first dropped digit (the first below the scale) and whether the rest is zero
  const u128 f10 = (C & mask) * 10;
  unsigned last = static_cast<unsigned>(f10 >> sh);
  bool vr_tz = (f10 & mask) == 0;
  int removed = 0;
  auto drop_digit = [&] {   // one decimal digit off all three, v's into `last`
    vr_tz &= last == 0;
    last = static_cast<unsigned>(vr % 10);
    vr /= 10;
    vp /= 10;
    vm /= 10;
    ++removed;
  };
  while (vp / 10 > vm / 10) {
    vm_tz &= vm % 10 == 0;
    drop_digit();
  }
  if (vm_tz)
    while (vm % 10 == 0) drop_digit();
  if (vr_tz && last == 5 && vr % 2 == 0) last = 4;   // a tie: to even
  digits = vr + ((vr == vm && !vm_tz) || last >= 5);
  exponent = removed - j;
  return true;
}

}  // namespace

char* write_number(char* p, double v) {
  std::uint64_t d;
  int k;
  if (!shortest_digits(std::abs(v), d, k)) return std::to_chars(p, p + 32, v).ptr;
  if (std::signbit(v)) *p++ = '-';
  // v = d 10^k = d1.d2..dn 10^x: printf's %f or %e, whichever is shorter
  // (%f on a tie), as std::to_chars chooses
  const int n = decimal_length(d);
  const int x = n - 1 + k;
  const int sci = n + (n > 1 ? 1 : 0) + 2 + (x >= 100 || x <= -100 ? 3 : 2);
  const int fixed = x >= 0 ? (n <= x + 1 ? x + 1 : n + 1) : n + 1 - x;
  if (fixed <= sci) {
    if (x < 0) {   // 0.00ddd
      *p++ = '0';
      *p++ = '.';
      for (int i = 0; i < -x - 1; ++i) *p++ = '0';
      put_digits(p, d, n);
      return p + n;
    }
    if (n <= x + 1) {   // ddd000
      put_digits(p, d, n);
      p += n;
      for (int i = 0; i < x + 1 - n; ++i) *p++ = '0';
      return p;
    }
    // ddd.ddd: the digits, then the integer part moved left by one
    put_digits(p + 1, d, n);
    std::memmove(p, p + 1, static_cast<std::size_t>(x + 1));
    p[x + 1] = '.';
    return p + n + 1;
  }
  // d.ddde-xx
  put_digits(p + 1, d, n);
  p[0] = p[1];
  if (n > 1) {
    p[1] = '.';
    p += n + 1;
  } else {
    p += 1;
  }
  *p++ = 'e';
  *p++ = x < 0 ? '-' : '+';
  const int ax = x < 0 ? -x : x;
  if (ax >= 100) {
    *p++ = static_cast<char>('0' + ax / 100);
    std::memcpy(p, kDigits2 + 2 * (ax % 100), 2);
  } else {
    std::memcpy(p, kDigits2 + 2 * ax, 2);
  }
  return p + 2;
}

std::string format_number(double v) {
  char buf[32];
  return std::string(buf, write_number(buf, v));
}

double rounded_degrees(double rad) {
  const double d = rad_to_deg(rad);
  return std::isfinite(d) ? std::round(d * 1e9) / 1e9 + 0.0 : d;
}

std::string format_degrees(double rad) { return format_number(rounded_degrees(rad)); }

std::string format_quantity(double v, std::string_view unit) {
  std::string s = format_number(v);
  if (!unit.empty()) {
    s += ' ';
    s += unit;
  }
  return s;
}

void require_value(bool ok, double v, const std::string& where, const std::string& key, std::string_view allowed,
                   std::string_view unit) {
  if (ok && std::isfinite(v)) return;
  // infinity is "> 0" too: say what it fails (hostile round 2 item 15)
  const bool says_finite = allowed.rfind("a finite", 0) == 0;
  throw InputError(where, key,
                   std::string("must be ") + (std::isfinite(v) || says_finite ? "" : "finite and ") +
                       std::string(allowed) + " (got " + format_quantity(v, unit) + ")");
}

namespace {
std::string with_unit(std::string text, std::string_view unit) {
  if (!unit.empty()) {
    text += ' ';
    text += unit;
  }
  return text;
}
}  // namespace

void require_finite(double v, const std::string& where, const std::string& key, std::string_view unit) {
  require_value(std::isfinite(v), v, where, key, "a finite number", unit);
}

void require_positive(double v, const std::string& where, const std::string& key, std::string_view unit) {
  require_value(std::isfinite(v) && v > 0, v, where, key, with_unit("> 0", unit), unit);
}

void require_non_negative(double v, const std::string& where, const std::string& key, std::string_view unit) {
  require_value(std::isfinite(v) && v >= 0, v, where, key, with_unit(">= 0", unit), unit);
}

void require_in(double v, double lo, double hi, const std::string& where, const std::string& key,
                std::string_view unit) {
  require_value(std::isfinite(v) && v >= lo && v <= hi, v, where, key,
                with_unit("in [" + format_number(lo) + ", " + format_number(hi) + "]", unit), unit);
}

}  // namespace levelice
