// libFuzzer: the CSV reader and record checks behind `replay` on arbitrary bytes. Each
// input either yields columns of finite numbers with a regular time step, or throws
// std::invalid_argument naming the row and column.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "io/csv.h"
#include "sim/noise_estimate.h"
#include "sim/record.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto columns = heavekit::io::read_csv_columns(text, "fuzz.csv", {"t", "a", "ref"});
    for (const auto& column : columns)
      for (double x : column)
        if (!std::isfinite(x)) __builtin_trap();
    const double dt = heavekit::sim::regular_time_step(columns[0], "fuzz.csv", "t");
    if (!(dt > 0.0) || !std::isfinite(heavekit::sim::estimate_noise(columns[1], 1.0 / dt).sigma2_m2_s3)) __builtin_trap();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
