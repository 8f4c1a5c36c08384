#include "args.hpp"

#include "levelice/error.hpp"

#include <charconv>
#include <cmath>

namespace levelice::cli {

namespace {
double number(const std::string& option, const std::string& text, std::string part) {
  while (!part.empty() && part.front() == ' ') part.erase(part.begin());
  while (!part.empty() && part.back() == ' ') part.pop_back();
  double v = 0;
  const auto r = std::from_chars(part.data(), part.data() + part.size(), v);
  if (part.empty() || r.ec != std::errc() || r.ptr != part.data() + part.size() || !std::isfinite(v))
    throw InputError(option, text, "'" + part + "' is not a number; expected a list 'a,b,c' or a range 'FROM:TO:STEP'");
  return v;
}
}  // namespace

std::vector<double> parse_values(const std::string& option, const std::string& text) {
  std::vector<double> out;
  if (text.find(':') != std::string::npos) {
    const auto a = text.find(':'), b = text.find(':', a + 1);
    if (b == std::string::npos || text.find(':', b + 1) != std::string::npos)
      throw InputError(option, text, "a range is 'FROM:TO:STEP' (three numbers)");
    const double from = number(option, text, text.substr(0, a));
    const double to = number(option, text, text.substr(a + 1, b - a - 1));
    const double step = number(option, text, text.substr(b + 1));
    require(step > 0, option, text, "STEP must be > 0");
    require(to >= from, option, text, "TO must be >= FROM");
    const double n = std::floor((to - from) / step + 1e-3);
    require(n < 10000, option, text, "more than 10000 values");
    // FROM + k STEP, rounded to 1e-12 so that e.g. -0.15 + 3 x 0.05 is 0, not 2.8e-17
    for (long k = 0; k <= static_cast<long>(n); ++k)
      out.push_back(std::round((from + static_cast<double>(k) * step) * 1e12) / 1e12 + 0.0);
    return out;
  }
  std::size_t start = 0;
  while (true) {
    const auto p = text.find(',', start);
    out.push_back(number(option, text, text.substr(start, p == std::string::npos ? std::string::npos : p - start)));
    if (p == std::string::npos) break;
    start = p + 1;
  }
  require(out.size() <= 10000, option, text, "more than 10000 values");
  return out;
}

}  // namespace levelice::cli
