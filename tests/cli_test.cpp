// The CLI as a user runs it: exit codes, messages, JSON shape, and untouched outputs.
#include <catch2/catch.hpp>
#include <complex>
#include <fstream>
#include <set>
#include <nlohmann/json.hpp>

#include "test_support.h"

using heavekit::test::run_cli;

TEST_CASE("version and help on every subcommand exit 0") {
  const auto version = run_cli("--version");
  CHECK(version.exit_code == 0);
  CHECK_THAT(version.out, Catch::StartsWith("heavekit "));
  for (const char* sub : {"", "variance", "response", "verify", "optimize", "sweep", "merge", "lookup", "simulate", "replay", "limit"}) {
    INFO(sub);
    const auto r = run_cli(std::string(sub) + " --help");
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.out, Catch::Contains("Usage") || Catch::Contains("OPTIONS"));
  }
  CHECK(run_cli("").exit_code == 2);
  CHECK(run_cli("frobnicate").exit_code == 2);
}

TEST_CASE("variance --json prints every method and their agreement") {
  const auto r = run_cli("variance --num 1,0,0 --den 1,0.282842712474619,0.04,0.00282842712474619,0.0001 --sigma2 1e-4 --json");
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["status"] == "ok");
  for (const char* m : {"analytic", "quadrature", "lyapunov", "ode"}) CHECK(j["variance"].contains(m));
  CHECK(j["variance"]["analytic"].get<double>() == Approx(1e-4 / (std::pow(2.0, 3.5) * 1e-3)).epsilon(1e-12));
  CHECK(j["max_rel_diff"].get<double>() < 1e-9);
  const auto one = nlohmann::json::parse(run_cli("variance --num 1 --den 1,1 --method lyapunov --json").out);
  CHECK(one["variance"].size() == 1);
}

TEST_CASE("variance: each bad input gives a clear message and exit 2") {
  struct Case {
    const char* args;
    const char* expect;  // in stdout (JSON status) or stderr
  };
  const Case cases[] = {
      {"--num 1 --den 1,-1 --json", "unstable"},
      {"--num 1 --den 1,0 --json", "marginal"},
      {"--num 1 --den 1,0,4 --json", "marginal"},
      {"--num 1,0,0 --den 1,1 --json", "improper"},
      {"--num 1,0 --den 1,1 --json", "not_strictly_proper"},
      {"--num 1,x --den 1,1", "--num[1]"},
      {"--num 1,,2 --den 1,1", "--num[1]"},
      {"--num 1, --den 1,1", "--num[1]"},
      {"--num nan --den 1,1", "--num[0]"},
      {"--num 1 --den 1,inf", "--den[1]"},
      {"--num 1 --den ''", "--den"},
      {"--num 1 --den 0", "denominator is zero"},
      {"--num 1 --den 1,1 --sigma2 -1", "--sigma2"},
      {"--num 1 --den 1,1 --sigma2 abc", "sigma2"},
      {"--num 1 --den 1,1 --method simpson", "simpson"},
      {"--den 1,1", "--num"},
  };
  for (const auto& c : cases) {
    INFO(c.args);
    const auto r = run_cli(std::string("variance ") + c.args);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.out + r.err, Catch::Contains(c.expect));
  }
}

TEST_CASE("response writes the documented CSV and JSON") {
  const auto csv = run_cli("response --filter standard --omega-c 0.05 --from 0.01 --to 10 --points 50");
  REQUIRE(csv.exit_code == 0);
  CHECK_THAT(csv.out, Catch::StartsWith("omega_rad_s,magnitude_db,phase_deg,rel_error\n"));
  CHECK(std::count(csv.out.begin(), csv.out.end(), '\n') == 51);
  const auto j = nlohmann::json::parse(
      run_cli("response --filter pole-zero --omega-c 0.08 --gain 1.2 --zero -0.05 --pole -0.1 --points 10 --json").out);
  CHECK(j["omega_rad_s"].size() == 10);
  CHECK(j["filter"] == "pole_zero");
  CHECK(j["denominator"].size() == 6);
}

TEST_CASE("response: bad input exits 2 and leaves an existing output file untouched") {
  const std::string path = std::string(HEAVEKIT_SOURCE_DIR) + "/build_response_test.csv";
  { std::ofstream(path) << "good content\n"; }
  const char* bad[] = {
      "--filter standard",                          // no --omega-c
      "--filter standard --omega-c 0",              // zero cutoff
      "--filter standard --omega-c -0.1",           // negative
      "--filter lead-lag --omega-c 0.1 --v 1",      // no --w
      "--filter pole-zero --omega-c 0.1 --gain 1",  // no zero/pole
      "--filter kalman --omega-c 0.1",              // unknown family
      "--filter standard --omega-c 0.1 --from 0",   // bad range
      "--filter standard --omega-c 0.1 --from 2 --to 1",
      "--filter standard --omega-c 0.1 --points 1",
      "--filter standard --omega-c nan",
  };
  for (const char* args : bad) {
    INFO(args);
    const auto r = run_cli(std::string("response ") + args + " --out " + path);
    CHECK(r.exit_code == 2);
    CHECK_FALSE(r.err.empty());
    std::ifstream in(path);
    std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(content == "good content\n");
  }
  std::remove(path.c_str());
}

TEST_CASE("verify --json has the documented shape and exits 0 whatever the verdicts") {
  const auto r = run_cli("verify --json --ratio-count 8 --omega-p-count 2");
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["tolerance"].get<double>() == 1e-6);
  REQUIRE(j["checks"].is_array());
  std::set<std::string> equations;
  for (const auto& c : j["checks"]) {
    equations.insert(c["equation"].get<std::string>());
    CHECK((c["status"] == "agree" || c["status"] == "disagree"));
    CHECK(c.contains("max_rel_error"));
    CHECK(c.contains("where"));
    if (c["status"] == "disagree") CHECK(c.contains("reason"));
  }
  for (const char* eq : {"4", "7", "10", "11", "12", "16", "19", "20", "22", "24", "25", "26", "27", "29"})
    CHECK(equations.count(eq) == 1);
  const auto table = run_cli("verify --ratio-count 8 --omega-p-count 2");
  CHECK(table.exit_code == 0);
  CHECK_THAT(table.out, Catch::Contains("DISAGREE") && Catch::Contains("agree,"));
}

TEST_CASE("verify: bad arguments exit 2 naming the value") {
  for (const char* args : {"--tolerance -1", "--tolerance nan", "--ratio-count 1", "--R 0", "--gamma 0.5", "--tolerance x"}) {
    INFO(args);
    const auto r = run_cli(std::string("verify ") + args);
    CHECK(r.exit_code == 2);
    CHECK_FALSE(r.err.empty());
  }
}

TEST_CASE("lookup --json has the shape of optimize --json plus a status list") {
  const std::string root = HEAVEKIT_SOURCE_DIR;
  const auto r = run_cli("lookup --omega-p 0.63 --amplitude 3 --sigma2 1e-4 --json", root);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["status"] == nlohmann::json::array({"ok"}));
  for (const char* f : {"standard", "lead_lag", "zero_displacement", "pole_zero"}) {
    CHECK(j["families"][f].contains("omega_c_rad_s"));
    CHECK(j["families"][f].contains("J"));
  }
  for (const char* k : {"gain", "zero", "pole"}) CHECK(j["families"]["pole_zero"].contains(k));
  // The interpolated design is within 1 % of the direct optimum there.
  const auto direct = nlohmann::json::parse(run_cli("optimize --omega-p 0.63 --amplitude 3 --sigma2 1e-4 --json").out);
  CHECK(j["families"]["pole_zero"]["J"].get<double>() <= 1.01 * direct["families"]["pole_zero"]["J"].get<double>());
  const auto out = nlohmann::json::parse(run_cli("lookup --omega-p 9 --amplitude 3 --sigma2 1 --json", root).out);
  CHECK(out["status"] == nlohmann::json::array({"omega_p_out_of_range", "sigma2_out_of_range"}));
  CHECK(run_cli("lookup --omega-p -1 --amplitude 3 --sigma2 1e-4", root).exit_code == 2);
  CHECK(run_cli("lookup --omega-p 0.6 --amplitude 3 --sigma2 1e-4 --tables /nonexistent.json", root).exit_code == 2);
}

TEST_CASE("the README's runtime example is the one compiled as a test") {
  const std::string root = HEAVEKIT_SOURCE_DIR;
  std::ifstream readme_in(root + "/README.md"), example_in(root + "/tests/readme_example_test.cpp");
  const std::string readme((std::istreambuf_iterator<char>(readme_in)), std::istreambuf_iterator<char>());
  const std::string example((std::istreambuf_iterator<char>(example_in)), std::istreambuf_iterator<char>());
  const std::string begin = "// --- README example begins ---\n", end = "// --- README example ends ---";
  const auto b = example.find(begin), e = example.find(end);
  REQUIRE(b != std::string::npos);
  REQUIRE(e != std::string::npos);
  const std::string block = example.substr(b + begin.size(), e - b - begin.size()) + "}\n";
  CHECK(readme.find("```cpp\n" + block + "```") != std::string::npos);
}

TEST_CASE("response --tune-at designs the phase corrections by (19), (20) and (25), as in Fig. 5") {
  const auto ll = nlohmann::json::parse(
      run_cli("response --filter lead-lag --omega-c 0.08 --tune-at 0.63 --from 0.63 --to 0.64 --points 2 --json").out);
  CHECK(ll["rel_error"][0].get<double>() < 1e-12);  // the error vanishes at ωp
  const auto zd = nlohmann::json::parse(
      run_cli("response --filter zero-displacement --omega-c 0.08 --tune-at 0.63 --from 0.63 --to 0.64 --points 2 --json").out);
  const double wc = 0.08, wp = 0.63;  // the corrected (26): ωc²|4ωp² − ωc²|/(ωc⁴ + ωp⁴)
  CHECK(zd["rel_error"][0].get<double>() ==
        Approx(wc * wc * std::abs(4 * wp * wp - wc * wc) / (std::pow(wc, 4) + std::pow(wp, 4))).epsilon(1e-9));
  CHECK(run_cli("response --filter lead-lag --omega-c 0.08 --tune-at 0.05").exit_code == 2);
}

TEST_CASE("limit --json prints the causal, delayed and non-causal errors, and the check") {
  const auto r = run_cli("limit --hs 6 --omega-p 0.63 --band 0.2,3 --sigma2 1e-4 --delay 2 --fir-taps 1000 --fir-rate 4 --json");
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["causal_rms_m"].get<double>() == Approx(0.1028).epsilon(0.01));
  CHECK(j["delayed_rms_m"].get<double>() < j["causal_rms_m"].get<double>());
  CHECK(j["noncausal_rms_m"].get<double>() < j["delayed_rms_m"].get<double>());
  CHECK(std::abs(j["fir_check"]["rel_diff"].get<double>()) < 0.01);
  CHECK(j["delay_s"] == 2.0);
  const auto text = run_cli("limit --tp 10 --hs 4 --noise-density 60 --no-check");
  CHECK(text.exit_code == 0);
  CHECK_THAT(text.out, Catch::Contains("causal limit"));
}

TEST_CASE("observe --json: the observer for a sea near its causal limit, a model error's cost, and bad input named") {
  const auto r = run_cli("observe --hs 6 --omega-p 0.63 --band 0.2,3 --sigma2 1e-6 --json");
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  // The same limit `limit` reports; the observer within 25 % of it (measured 1.17×).
  CHECK(j["causal_limit_rms_m"].get<double>() == Approx(0.01958).epsilon(0.01));
  CHECK(j["rms_over_causal_limit"].get<double>() > 1.0);
  CHECK(j["rms_over_causal_limit"].get<double>() < 1.25);
  CHECK(j["model"]["pairs"].size() == 5);
  CHECK(j["kalman"]["gain"].size() == 13);
  const auto high = nlohmann::json::parse(run_cli("observe --hs 6 --omega-p 0.63 --band 0.2,3 --sigma2 1e-6 --peak-error 0.1 --json").out);
  CHECK(high["rms_over_causal_limit"].get<double>() > 1.5 * j["rms_over_causal_limit"].get<double>());  // measured 2.07×
  // --response: e(ω) = |1 − (iω)² G| agrees with the magnitude and the unwrapped phase it is printed with,
  // and at the peak and above it the filter is the double integrator to 1 dB.
  const auto resp = nlohmann::json::parse(run_cli("observe --hs 6 --omega-p 0.63 --band 0.1,12 --sigma2 1e-6 --json --response").out);
  const auto& g = resp["response"];
  REQUIRE(g["omega_rad_s"].size() == 300);
  for (std::size_t i = 0; i < 300; i += 13) {
    const double w = g["omega_rad_s"][i], m = std::pow(10.0, g["magnitude_db"][i].get<double>() / 20.0);
    const double phase = g["phase_deg"][i].get<double>() * M_PI / 180.0;
    CHECK(std::abs(1.0 + w * w * std::polar(m, phase)) == Approx(g["rel_error"][i].get<double>()).margin(1e-9).epsilon(1e-6));
    if (w >= 0.6 && w <= 3.0) CHECK(std::fabs(g["magnitude_db"][i].get<double>() + 40.0 * std::log10(w)) < 1.0);
  }
  CHECK(std::fabs(resp["kalman"]["direct_feedthrough_m_per_m_s2"].get<double>()) < 0.5);
  const auto bad = run_cli("observe --hs 6 --tp 10 --sigma2 1e-6 --peak-error 3");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Contains("--peak-error"));
}

TEST_CASE("limit --bias-walk and --scale-error: the sensor's slow errors raise the bound, and bad values are named") {
  const auto white = nlohmann::json::parse(run_cli("limit --tp 10 --hs 4 --noise-density 60 --no-check --json").out);
  const auto r = run_cli("limit --tp 10 --hs 4 --noise-density 60 --bias-walk 6.492e-10 --scale-error 1e-3 --no-check --json");
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["sensor"]["bias_random_walk_m2_s5"].get<double>() == 6.492e-10);
  CHECK(j["sensor"]["scale_floor_rms_m"].get<double>() == Approx(1e-3 * j["signal_rms_m"].get<double>()));
  CHECK(j["causal_rms_m"].get<double>() > 1.15 * white["causal_rms_m"].get<double>());  // 9.1 → 11.3 mm (docs/limit.md)
  for (const char* bad : {"--bias-walk -1e-9", "--bias-walk x", "--scale-error 0.5"}) {
    INFO(bad);
    const auto b = run_cli(std::string("limit --tp 10 --hs 4 --noise-density 60 --no-check ") + bad);
    CHECK(b.exit_code == 2);
    CHECK_THAT(b.err, Catch::Contains(std::string(bad).substr(0, std::string(bad).find(' '))));
  }
}

TEST_CASE("limit: a check that fails exits 3 and says why on stderr - the default band follows the peak") {
  // A sharp band edge at 0.8 ωp, untapered: the cepstrum cannot resolve it (limit/wiener.h).
  const auto failed = run_cli("limit --hs 4 --omega-p 0.2513 --band 0.2,3 --edge-taper 0 --sigma2 1.73e-7 --json");
  CHECK(failed.exit_code == 3);
  CHECK_THAT(failed.err, Catch::Contains("check failed"));
  const auto j = nlohmann::json::parse(failed.out);
  CHECK(j["check"]["status"] == "failed");
  const auto passed = run_cli("limit --hs 4 --omega-p 0.2513 --sigma2 1.73e-7 --delay 150 --json");
  REQUIRE(passed.exit_code == 0);
  const auto k = nlohmann::json::parse(passed.out);
  CHECK(k["check"]["status"] == "passed");
  CHECK(k["sea"]["band_rad_s"][0].get<double>() == Approx(0.35 * 0.2513));
  CHECK(k["delayed_fir_check"]["rel_diff"].get<double>() > -0.005);
  CHECK(k["delayed_rms_m"].get<double>() == Approx(0.00276).epsilon(0.02));  // the issue's --band 0.1,3 figure
}

TEST_CASE("limit --from-start --json: the error against time after power-on, settling on the fitted sea's limit") {
  const auto r = run_cli("limit --hs 4 --tp 11 --sigma2 1e-6 --no-check --from-start --from-start-duration 300 --json");
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out)["from_start"];
  CHECK(j["t_s"].size() == 301);
  CHECK(j["heave_rms_m"][0].get<double>() > 10.0 * j["settled_rms_m"].get<double>());
  CHECK(j["settled_rms_m"].get<double>() == Approx(j["limit_of_fit_rms_m"].get<double>()).epsilon(0.02));
  CHECK(j["bias_prior_m_s2"] == 0.03);
}
