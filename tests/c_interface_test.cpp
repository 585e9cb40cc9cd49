// The C interface (src/runtime/c/heavekit_runtime.h) against the C++ API: the C99 program
// tests/c_interface/main.c runs a record through it, this runs the same record through
// AdaptiveHeaveFilter and DelayedHeave with the options the C interface maps to, and every
// output of every sample must be identical, bit for bit.
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "heave_higher_order.hpp"
#include "heave_tables.hpp"
#include "heavekit/runtime/delayed_heave.h"
#include "heavekit_runtime.h"
#include "sim/scenario.h"
#include "test_support.h"

namespace {

using namespace heavekit;

struct Row {  // as tests/c_interface/main.c writes it
  float heave_m, heave_rate_m_s;
  unsigned status;
  float delayed_heave_m;
  unsigned delayed_status;
};

std::vector<Row> run_cpp(const std::vector<float>& input, runtime::FilterFamily family, float sigma2) {
  runtime::AdaptiveOptions<float> o;
  o.sigma2 = sigma2;
  o.family = family;
  o.sea.update_stages_per_sample = 1;  // the C interface's defaults: the estimator's update spread,
  o.small_steps.enabled = false;       // and no small-step watch (its design's stack, heavekit_runtime.h)
  using Filter = runtime::AdaptiveHeaveFilter<float, HEAVEKIT_C_FFT_SIZE, HEAVEKIT_C_POWER_ON_MODELS>;
  static Filter filter(runtime::view_with_higher_order<tables::Table, tables::higher_order::Table>(), o);
  filter = Filter(runtime::view_with_higher_order<tables::Table, tables::higher_order::Table>(), o);
  runtime::DelayedOptions<float> d;
  d.delay_s = 30.0f;
  d.design_units_per_step = 1;  // the C interface's default: the design spread over steps
  static runtime::DelayedHeave<float, 384, HEAVEKIT_C_DELAY_SAMPLES> delayed(d);
  delayed = runtime::DelayedHeave<float, 384, HEAVEKIT_C_DELAY_SAMPLES>(d);
  std::vector<Row> rows;
  for (float a : input) {
    const auto now = filter.step(a);
    const auto late = delayed.step(filter, now);
    rows.push_back({now.heave_m, now.heave_rate_m_s, now.status, late.heave_m, late.status});
  }
  return rows;
}

}  // namespace

TEST_CASE("the C interface gives the C++ API's output, bit for bit, for pole-zero and the higher order") {
  sim::Scenario s = sim::scenario("transients");  // power-on bias and two bias steps: every path
  s.duration_s = 2100.0;
  const sim::Trial trial = sim::run_trial(s);
  std::vector<float> input(trial.accelerometer_m_s2.begin(), trial.accelerometer_m_s2.end());
  const std::string dir = (std::filesystem::temp_directory_path() / "heavekit_c_interface").string();
  std::filesystem::create_directories(dir);
  const std::string in = dir + "/input.f32";
  {
    std::ofstream f(in, std::ios::binary);
    f.write(reinterpret_cast<const char*>(input.data()), std::streamsize(input.size() * sizeof(float)));
  }
  const float sigma2 = float(s.imu.sigma2_m2_s3);
  for (auto [family, name] : {std::pair{runtime::FilterFamily::pole_zero, "3"}, {runtime::FilterFamily::higher_order, "4"}}) {
    INFO("family " << name);
    const std::string out = dir + "/output_" + name + ".bin";
    char sigma2_text[32];
    std::snprintf(sigma2_text, sizeof sigma2_text, "%.9g", double(sigma2));
    const auto r = test::run_command(std::string(HEAVEKIT_C_INTERFACE_PROGRAM) + " " + in + " " + out + " " + name +
                                             " " + sigma2_text);
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    std::ifstream f(out, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    REQUIRE(bytes.size() == input.size() * sizeof(Row));
    std::vector<Row> c(input.size());
    std::memcpy(c.data(), bytes.data(), bytes.size());
    const std::vector<Row> cpp = run_cpp(input, family, sigma2);
    std::size_t differing = 0, delayed_active = 0;
    for (std::size_t k = 0; k < cpp.size(); ++k) {
      differing += std::memcmp(&c[k], &cpp[k], sizeof(Row)) != 0;
      delayed_active += cpp[k].delayed_heave_m != 0.0f;
    }
    CHECK(differing == 0);
    CHECK(delayed_active > cpp.size() / 2);  // the delayed output was running, not zero
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("the C interface's storage constant bounds the C++ objects, without waste") {
  const double used = double(heavekit_filter_used_bytes()), reserved = double(sizeof(heavekit_filter));
  CHECK(used <= reserved);
  CHECK(used >= 0.85 * reserved);
}
