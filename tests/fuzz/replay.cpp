// Replays the fuzzers' seed corpus and every regression input (inputs a
// fuzzer once crashed on) through the same entry points, in the ordinary
// (gcc) build: a fixed crash stays fixed.  Add a finding by copying the
// file from build-fuzz/findings/ into tests/fuzz/regressions/<target>/.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int fuzz_scene_one(const std::uint8_t* data, std::size_t size);
extern "C" int fuzz_hull_one(const std::uint8_t* data, std::size_t size);

namespace fs = std::filesystem;

namespace {
std::size_t replay(const std::string& target, int (*fn)(const std::uint8_t*, std::size_t)) {
  std::size_t n = 0;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(LEVELICE_SOURCE_DIR) / "tests/fuzz" / kind / target;
    if (!fs::exists(dir)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().filename() != ".keep") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      INFO(f.string());
      std::ifstream in(f, std::ios::binary);
      const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      CHECK(fn(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()) == 0);
      ++n;
    }
  }
  return n;
}
}  // namespace

TEST_CASE("the scene fuzzer's corpus and regressions replay cleanly", "[fuzz]") {
  CHECK(replay("scene", fuzz_scene_one) >= 40);
}

TEST_CASE("the hull fuzzer's corpus and regressions replay cleanly", "[fuzz]") {
  CHECK(replay("hull", fuzz_hull_one) >= 2);
}
