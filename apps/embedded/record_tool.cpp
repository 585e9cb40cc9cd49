// heavekit_record: the records `make embedded` feeds its firmware, and the comparison of
// what a QEMU run wrote with what the host build of the same firmware wrote.
//   heavekit_record write --scenario realistic-mems --real float --out record.bin --truth truth.bin
//   heavekit_record compare --real float --record record.bin --truth truth.bin target.bin host.bin
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "sim/scenario.h"

namespace {

struct RecordHeader {  // as firmware.c reads it
  char magic[8] = {'H', 'K', 'R', 'E', 'C', '0', '1', 0};
  std::uint32_t count = 0, real_bytes = 0;
  float sample_rate_hz = 0, sigma2_m2_s3 = 0, omega_p_rad_s = 0, amplitude_m = 0;
};
static_assert(sizeof(RecordHeader) == 32, "the firmware's record header");

template <class Real>
std::string bytes_of(const std::vector<double>& x) {
  std::string out(x.size() * sizeof(Real), '\0');
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Real v = static_cast<Real>(x[i]);
    std::memcpy(&out[i * sizeof(Real)], &v, sizeof(Real));
  }
  return out;
}

std::vector<double> read_reals(const std::string& path, int real_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read " + path);
  const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<double> out(s.size() / real_bytes);
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (real_bytes == 4) {
      float v;
      std::memcpy(&v, &s[i * 4], 4);
      out[i] = v;
    } else {
      std::memcpy(&out[i], &s[i * 8], 8);
    }
  }
  return out;
}

int real_bytes_of(const std::string& real) {
  if (real == "float") return 4;
  if (real == "double") return 8;
  throw std::invalid_argument("--real must be float or double, got '" + real + "'");
}

// The sample rate from a record's header [Hz].
double sample_rate_of(const std::string& path) {
  if (path.empty()) throw std::invalid_argument("--truth needs --record (the record's header gives the sample rate)");
  std::ifstream in(path, std::ios::binary);
  RecordHeader h;
  if (!in.read(reinterpret_cast<char*>(&h), sizeof h) || std::memcmp(h.magic, RecordHeader{}.magic, sizeof h.magic) != 0)
    throw std::invalid_argument("--record " + path + ": not a heavekit record");
  if (!(h.sample_rate_hz > 0.0f) || !std::isfinite(h.sample_rate_hz))
    throw std::invalid_argument("--record " + path + ": sample_rate_hz " + std::to_string(h.sample_rate_hz) + " is not a rate");
  return h.sample_rate_hz;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"heavekit_record: records for the Cortex-M firmware, and the comparison of its heave with the host's"};
  app.require_subcommand(1);
  std::string scenario = "realistic-mems", real = "float", out, truth, record, a, b;
  double duration_s = 3600, skip_s = 600;
  CLI::App* write = app.add_subcommand("write", "simulate a record and write it in the firmware's format");
  write->add_option("--scenario", scenario, "named scenario (heavekit simulate --list-scenarios)");
  write->add_option("--duration", duration_s, "record length [s]")->check(CLI::Range(60.0, 86400.0));
  write->add_option("--real", real, "float or double: the firmware build's type");
  write->add_option("--out", out, "the record")->required();
  write->add_option("--truth", truth, "the true heave, as doubles [m]");
  CLI::App* compare = app.add_subcommand("compare", "the largest heave difference between two firmware outputs");
  compare->add_option("--real", real, "float or double");
  compare->add_option("--truth", truth, "the true heave, for each output's RMS error after --skip");
  compare->add_option("--record", record, "the record both were fed: its header gives the sample rate for --skip");
  compare->add_option("--skip", skip_s, "seconds left out of the RMS error (settling) [s]")->check(CLI::Range(0.0, 86400.0));
  compare->add_option("target", a, "heave_<family>.bin from QEMU")->required();
  compare->add_option("host", b, "heave_<family>.bin from the host build")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    const int rb = real_bytes_of(real);
    if (*write) {
      heavekit::sim::Scenario s = heavekit::sim::scenario(scenario);
      s.duration_s = duration_s;
      const heavekit::sim::Trial trial = heavekit::sim::run_trial(s);
      const heavekit::sim::HeaveTruth sea =
          heavekit::sim::heave_truth(s.sea, s.vessel, s.band_low_rad_s(), s.band_high_rad_s());
      RecordHeader h;
      h.count = static_cast<std::uint32_t>(trial.accelerometer_m_s2.size());
      h.real_bytes = static_cast<std::uint32_t>(rb);
      h.sample_rate_hz = static_cast<float>(s.sample_rate_hz);
      h.sigma2_m2_s3 = static_cast<float>(s.imu.sigma2_m2_s3);
      h.omega_p_rad_s = static_cast<float>(sea.omega_p_rad_s);
      h.amplitude_m = static_cast<float>(sea.amplitude_m);
      std::string bytes(reinterpret_cast<const char*>(&h), sizeof h);
      bytes += rb == 4 ? bytes_of<float>(trial.accelerometer_m_s2) : bytes_of<double>(trial.accelerometer_m_s2);
      std::vector<std::pair<std::string, std::string>> files{{out, bytes}};
      if (!truth.empty()) files.push_back({truth, bytes_of<double>(trial.truth.heave_m)});
      heavekit::io::write_files_atomically(files);
      std::printf("record: %s, %u samples at %g Hz, sigma2 %.7g (m/s^2)^2 s, omega_p %.4g rad/s, Ap %.4g m\n",
                  scenario.c_str(), h.count, double(h.sample_rate_hz), double(h.sigma2_m2_s3), sea.omega_p_rad_s,
                  sea.amplitude_m);
      return 0;
    }
    const double sample_rate_hz = truth.empty() ? 0.0 : sample_rate_of(record);
    const std::vector<double> x = read_reals(a, rb), y = read_reals(b, rb);
    if (x.size() != y.size() || x.empty())
      throw std::invalid_argument(a + " and " + b + " differ in length (" + std::to_string(x.size()) + " and " +
                                  std::to_string(y.size()) + " reals)");
    double max_now = 0, max_late = 0;
    for (std::size_t i = 0; i + 1 < x.size(); i += 2) {
      if (!std::isfinite(x[i]) || !std::isfinite(x[i + 1])) throw std::invalid_argument(a + ": not finite at " + std::to_string(i / 2));
      max_now = std::fmax(max_now, std::fabs(x[i] - y[i]));
      max_late = std::fmax(max_late, std::fabs(x[i + 1] - y[i + 1]));
    }
    std::printf("max_heave_diff_m=%.3g max_delayed_diff_m=%.3g", max_now, max_late);
    if (!truth.empty()) {
      const std::vector<double> t = read_reals(truth, 8);
      if (t.size() * 2 != x.size()) throw std::invalid_argument(truth + " does not match " + a);
      const std::size_t skip = static_cast<std::size_t>(skip_s * sample_rate_hz);
      double e2 = 0;
      std::size_t n = 0;
      for (std::size_t k = skip; k < t.size(); ++k, ++n) e2 += (x[2 * k] - t[k]) * (x[2 * k] - t[k]);
      std::printf(" rms_error_m=%.4g", n ? std::sqrt(e2 / double(n)) : 0.0);
    }
    std::printf("\n");
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "heavekit_record: " << e.what() << "\n";
    return 2;
  }
}
