// libFuzzer target: a scene document (TOML) as a user might write it, then
// `--set` overrides.  Any input must either load into a valid Scenario or
// throw InputError; crashes, hangs, sanitizer reports and other exceptions
// are findings.  The first line of the input that starts with "#set " is
// applied as an override, to fuzz apply_overrides too.
#include "levelice/error.hpp"
#include "levelice/scenes/loader.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // the scene's relative ship path resolves against the shipped scenes/
    levelice::Scenario s = levelice::load_scenario_text(text, std::string(LEVELICE_SCENES_DIR) + "/fuzz.toml");
    // a scene that loads is valid: these hold for every accepted input
    if (!(s.ice.thickness > 0) || !(s.stepper.dt > 0) || !s.ship.hull) std::abort();
    const auto p = text.find("#set ");
    if (p != std::string::npos) {
      const auto e = text.find('\n', p);
      levelice::apply_overrides(s, {text.substr(p + 5, e == std::string::npos ? std::string::npos : e - p - 5)});
    }
  } catch (const levelice::InputError&) {
    // refused with a message: fine
  }
  return 0;
}
