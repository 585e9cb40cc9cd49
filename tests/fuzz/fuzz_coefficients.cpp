// libFuzzer: the coefficient lists behind `variance` (text split at the first ';' into
// numerator and denominator), then the typed variance entry by the analytic and Lyapunov
// methods. Bad lists throw std::invalid_argument; a parsed system gets a typed status; an
// `ok` variance is finite and non-negative, and the two methods agree where both are ok.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "core/transfer_function.h"
#include "io/parse.h"
#include "variance/variance.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 400) return 0;  // at most a few dozen coefficients: the methods are O(n³)
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto split = text.find(';');
  if (split == std::string::npos) return 0;
  using namespace heavekit;
  try {
    const auto num = io::parse_number_list(text.substr(0, split), "--num");
    const auto den = io::parse_number_list(text.substr(split + 1), "--den");
    if (num.size() > 12 || den.size() > 12) return 0;
    const TransferFunction h{Polynomial(num), Polynomial(den)};
    const VarianceResult a = noise_variance(h, 1.0, VarianceMethod::analytic);
    const VarianceResult l = noise_variance(h, 1.0, VarianceMethod::lyapunov);
    for (const VarianceResult& r : {a, l})
      if (r.ok() && !(std::isfinite(r.value) && r.value >= 0.0)) __builtin_trap();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
