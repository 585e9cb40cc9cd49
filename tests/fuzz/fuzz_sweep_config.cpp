// libFuzzer: the sweep configuration parser and validator on arbitrary text. Any input
// must either parse into a configuration that passes validation or throw
// std::invalid_argument; nothing else (no crash, no other exception, no sanitizer report).
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "sweep/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const heavekit::sweep::SweepConfig config = heavekit::sweep::parse_config(text, "fuzz.json");
    if (config.point_count() > 200000 || config.point_count() == 0) __builtin_trap();  // the validator bounds the grid
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
