// The sweep as a user runs it: configs, determinism, shards, atomic outputs, staleness.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/sha256.h"
#include "sweep/config.h"
#include "test_support.h"

using heavekit::test::run_cli;
namespace fs = std::filesystem;

namespace {

const std::string kSmallConfig = R"({
  "axes": {
    "omega_p_rad_s": {"min": 0.4, "max": 1.2, "count": 3, "spacing": "log"},
    "amplitude_m": {"min": 0.5, "max": 4.0, "count": 2, "spacing": "log"},
    "sigma2_m2_s3": {"min": 1e-6, "max": 1e-4, "count": 3, "spacing": "log"}
  },
  "solver": {"starts": 3},
  "interpolation_samples": 5
})";

std::string temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("heavekit_sweep_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string slurp(const std::string& path) { return heavekit::io::read_file(path); }

}  // namespace

TEST_CASE("sha256 matches the FIPS 180-2 test vectors") {
  CHECK(heavekit::io::sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(heavekit::io::sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(heavekit::io::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST_CASE("output is byte-identical whatever --jobs is, and merged shards equal a single run") {
  const std::string dir = temp_dir("determinism");
  const std::string config = write(dir, "small.json", kSmallConfig);
  for (const char* sub : {"one", "two", "shards", "merged"}) fs::create_directories(dir + "/" + sub);
  REQUIRE(run_cli("sweep --quiet --config " + config + " --out " + dir + "/one --jobs 1").exit_code == 0);
  REQUIRE(run_cli("sweep --quiet --config " + config + " --out " + dir + "/two --jobs 2").exit_code == 0);
  CHECK(slurp(dir + "/one/heave_tables.hpp") == slurp(dir + "/two/heave_tables.hpp"));
  CHECK(slurp(dir + "/one/heave_tables.json") == slurp(dir + "/two/heave_tables.json"));
  for (const char* shard : {"1/3", "2/3", "3/3"})
    REQUIRE(run_cli("sweep --quiet --config " + config + " --out " + dir + "/shards --shard " + shard).exit_code == 0);
  const auto merged = run_cli("merge --config " + config + " --out " + dir + "/merged " + dir +
                              "/shards/heave_tables.shard-1-of-3.json " + dir + "/shards/heave_tables.shard-2-of-3.json " +
                              dir + "/shards/heave_tables.shard-3-of-3.json");
  REQUIRE(merged.exit_code == 0);
  CHECK(slurp(dir + "/one/heave_tables.hpp") == slurp(dir + "/merged/heave_tables.hpp"));
  CHECK(slurp(dir + "/one/heave_tables.json") == slurp(dir + "/merged/heave_tables.json"));
  // A missing shard is an error, not a silently partial table.
  const auto partial = run_cli("merge --config " + config + " --out " + dir + "/merged " + dir +
                               "/shards/heave_tables.shard-1-of-3.json");
  CHECK(partial.exit_code == 2);
  CHECK_THAT(partial.err, Catch::Contains("none of the shards"));
  fs::remove_all(dir);
}

// Not under the sanitizers: Ipopt's serial solves of every point take minutes there, and
// the Release run checks the same path.
#ifndef HEAVEKIT_SANITIZED
TEST_CASE("the Ipopt cross-check runs under parallel jobs and agrees with NLopt") {
  const std::string dir = temp_dir("cross_check");
  const std::string config = write(dir, "small.json", kSmallConfig);
  const auto r = run_cli("sweep --quiet --config " + config + " --out " + dir + " --jobs 2 --cross-check ipopt");
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("Ipopt cross-check"));
  const auto j = nlohmann::json::parse(slurp(dir + "/heave_tables.json"));
  CHECK(j["summary"]["max_ipopt_rel_diff"].get<double>() < 1e-6);
  for (const auto& point : j["points"]) CHECK(point["cross_check"]["ipopt_status"] == "ok");
  fs::remove_all(dir);
}
#endif

TEST_CASE("bad configurations exit 2 naming the field and leave existing outputs byte-identical") {
  const std::string dir = temp_dir("bad");
  write(dir, "heave_tables.hpp", "// good header\n");
  write(dir, "heave_tables.json", "{\"good\": true}\n");
  auto replace = [](std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    return text.replace(at, from.size(), to);
  };
  const std::string c = kSmallConfig;
  struct Case {
    std::string config, expect;
  };
  const std::vector<Case> cases{
      {replace(c, "\"count\": 3, \"spacing\": \"log\"}", "\"spacing\": \"log\"}"), "axes.omega_p_rad_s.count: missing"},
      {replace(c, "\"min\": 0.4", "\"min\": \"0.4\""), "axes.omega_p_rad_s.min: must be a number"},
      {replace(c, "\"min\": 0.4, \"max\": 1.2", "\"min\": 1.2, \"max\": 0.4"), "reversed"},
      {replace(c, "\"min\": 0.5, \"max\": 4.0, \"count\": 2", "\"min\": 0.5, \"max\": 0.5, \"count\": 2"), "empty"},
      {replace(c, "\"min\": 1e-6", "\"min\": -1e-6"), "axes.sigma2_m2_s3.min"},
      {replace(c, "\"min\": 0.4", "\"min\": NaN"), "not valid JSON"},
      {replace(c, "\"min\": 0.4", "\"min\": 5555E555"), "not valid JSON"},  // beyond double: found by fuzz_sweep_config
      {replace(c, "\"count\": 2", "\"count\": 0"), "axes.amplitude_m.count"},
      {replace(c, "\"count\": 2", "\"count\": 2.5"), "must be an integer"},
      {replace(c, "\"spacing\": \"log\"}\n  }", "\"spacing\": \"cubic\"}\n  }"), "spacing"},
      {replace(c, "\"solver\": {\"starts\": 3}", "\"solver\": {\"local_algorithm\": \"simplex\"}"), "simplex"},
      {replace(c, "\"solver\": {\"starts\": 3}", "\"solver\": {\"strats\": 3}"), "solver.strats: unknown field"},
      {replace(c, "\"solver\": {\"starts\": 3}", "\"cost\": {\"weights\": [1, 1]}"), "cost.weights"},
      {replace(c, "\"solver\": {\"starts\": 3}", "\"cost\": {\"frequency_ratios\": [1.5, 0.75]}"), "frequency_ratios[0]"},
      {replace(c, "\"solver\": {\"starts\": 3}", "\"constraints\": {\"pole_ratio_min\": -1}"), "pole_ratio_min"},
      {replace(c, "\"solver\": {\"starts\": 3}", "\"constraints\": {\"gain_min\": 3, \"gain_max\": 2}"), "gain_min"},
      {replace(c, "\"solver\": {\"starts\": 3}", "\"output\": {\"header\": \"../x.hpp\"}"), "output.header"},
      {replace(replace(replace(c, "\"count\": 3", "\"count\": 100"), "\"count\": 2", "\"count\": 100"), "\"count\": 3",
               "\"count\": 100"),
       "more than 200000"},
      {"[1, 2, 3]", "must be an object"},
      {"{", "not valid JSON"},
      {"{}", "axes: missing"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    INFO(cases[i].expect);
    const std::string config = write(dir, "bad" + std::to_string(i) + ".json", cases[i].config);
    const auto r = run_cli("sweep --quiet --config " + config + " --out " + dir);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains(cases[i].expect));
  }
  const std::string good = write(dir, "good.json", kSmallConfig);
  for (const char* args : {"--jobs 0", "--shard 3/2", "--shard x", "--cross-check snopt"}) {
    INFO(args);
    CHECK(run_cli("sweep --quiet --config " + good + " --out " + dir + " " + args).exit_code == 2);
  }
  CHECK(run_cli("sweep --quiet --config " + dir + "/missing.json --out " + dir).exit_code == 2);
  CHECK(run_cli("sweep --quiet --config " + good + " --out /proc/heavekit").exit_code == 2);
  CHECK(slurp(dir + "/heave_tables.hpp") == "// good header\n");
  CHECK(slurp(dir + "/heave_tables.json") == "{\"good\": true}\n");
  fs::remove_all(dir);
}

TEST_CASE("the committed tables name the committed configuration's hash on line 1") {
  const std::string root = HEAVEKIT_SOURCE_DIR;
  const std::pair<const char*, std::vector<const char*>> configs[] = {
      {"/tables/default.json", {"/tables/heave_tables.hpp", "/tables/heave_tables.json"}},
      // The controller slices (issue 19): built into the Cortex-M images by `make embedded`.
      {"/tables/controller/m4f.json", {"/tables/controller/heave_tables_m4f.hpp", "/tables/controller/heave_tables_m4f.json"}},
      {"/tables/controller/m7.json",
       {"/tables/controller/heave_tables_m7.hpp", "/tables/controller/heave_tables_m7.json",
        "/tables/controller/heave_higher_order_imu.hpp", "/tables/controller/heave_higher_order_imu.json"}}};
  for (const auto& [config, files] : configs) {
    const std::string hash = heavekit::io::sha256_hex(slurp(root + config));
    for (const char* file : files) {
      const std::string text = slurp(root + file);
      const std::string first_line = text.substr(0, text.find('\n'));
      INFO(file << " is stale: run `make tables`");
      CHECK_THAT(first_line, Catch::Contains("GENERATED by heavekit") && Catch::Contains(hash));
    }
  }
}

#ifndef HEAVEKIT_SANITIZED
TEST_CASE("regenerating the default tables reproduces the committed files byte for byte") {
  const std::string root = HEAVEKIT_SOURCE_DIR;
  const std::string dir = temp_dir("regenerate");
  // Run from the source folder so the recorded config name matches `make tables`.
  const auto r = run_cli("sweep --quiet --config tables/default.json --out " + dir + " --jobs 2", root);
  REQUIRE(r.exit_code == 0);
  INFO("the committed tables are stale: run `make tables` and commit tables/");
  CHECK(slurp(dir + "/heave_tables.hpp") == slurp(root + "/tables/heave_tables.hpp"));
  CHECK(slurp(dir + "/heave_tables.json") == slurp(root + "/tables/heave_tables.json"));
  for (const char* slice : {"m4f", "m7"}) {  // the controller slices: a second each
    const std::string config = std::string("tables/controller/") + slice + ".json";
    REQUIRE(run_cli("sweep --quiet --config " + config + " --out " + dir + " --jobs 2", root).exit_code == 0);
    for (const std::string& file : {std::string("heave_tables_") + slice + ".hpp", std::string("heave_tables_") + slice + ".json"})
      CHECK(slurp(dir + "/" + file) == slurp(root + "/tables/controller/" + file));
  }
  fs::remove_all(dir);
}
#endif
