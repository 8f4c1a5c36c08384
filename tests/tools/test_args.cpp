// List and range arguments of the command line.
#include "cli/sweep.hpp"

#include "levelice/error.hpp"

#include <catch2/catch.hpp>

using levelice::cli::parse_values;

TEST_CASE("ranges and lists of values", "[args]") {
  CHECK(parse_values("--x", "2,5") == std::vector<double>{2, 5});
  CHECK(parse_values("--x", "0.2:1.4:0.2").size() == 7);
  CHECK(parse_values("--x", "0.2:1.4:0.2").back() == 1.4);
  // no drift, no -0 or 1e-17 where 0 is meant
  const auto v = parse_values("--x", "-0.15:0:0.05");
  REQUIRE(v.size() == 4);
  CHECK(v[3] == 0.0);
  CHECK(v[1] == -0.1);
  CHECK_THROWS_WITH(parse_values("--thickness", "0.2:x:0.1"), Catch::Contains("--thickness") && Catch::Contains("'x'"));
  CHECK_THROWS_WITH(parse_values("--x", "1:2"), Catch::Contains("FROM:TO:STEP"));
  CHECK_THROWS_WITH(parse_values("--x", "1:2:0"), Catch::Contains("STEP must be > 0"));
  CHECK_THROWS_WITH(parse_values("--x", "1,,2"), Catch::Contains("empty item"));
  CHECK_THROWS_WITH(parse_values("--x", "0:1e9:1"), Catch::Contains("10000"));
}
