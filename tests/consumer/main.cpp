#include <cstdio>

#include "heave_tables.hpp"
#include "heavekit/runtime/adaptive_heave_filter.h"

int main() {
  using namespace heavekit::runtime;
  static AdaptiveHeaveFilter<float> filter(view_of<heavekit::tables::Table>(), AdaptiveOptions<float>{});
  AdaptiveOutput<float> out;
  for (int k = 0; k < 1000; ++k) out = filter.step(9.80665f);
  std::printf("consumer: heave %g m, status %u\n", double(out.heave_m), out.status);
  return out.heave_m == out.heave_m ? 0 : 1;
}
