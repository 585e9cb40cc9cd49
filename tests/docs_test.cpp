// The documentation against the program: every option of every subcommand appears in the
// README, the figures the README shows exist, and notebooks are committed without outputs.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "test_support.h"

using heavekit::test::run_cli;

namespace {
const std::string source = HEAVEKIT_SOURCE_DIR;
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

TEST_CASE("every long option of every subcommand's --help is in the README") {
  const std::string readme = slurp(source + "/README.md");
  REQUIRE_FALSE(readme.empty());
  for (const char* sub : {"variance", "response", "verify", "optimize", "sweep", "merge", "lookup", "simulate", "replay"}) {
    const auto help = run_cli(std::string(sub) + " --help");
    REQUIRE(help.exit_code == 0);
    const std::regex option("--[a-z0-9][a-z0-9-]*");
    std::set<std::string> options;
    for (auto it = std::sregex_iterator(help.out.begin(), help.out.end(), option); it != std::sregex_iterator(); ++it)
      options.insert(it->str());
    CHECK(options.size() > 1);
    for (const auto& o : options) {
      if (o == "--help") continue;
      INFO(sub << " " << o);
      CHECK(readme.find(o) != std::string::npos);
    }
    CHECK(readme.find(std::string("heavekit ") + sub) != std::string::npos);
  }
}

TEST_CASE("the figures the README shows exist, and notebooks are committed without outputs") {
  const std::string readme = slurp(source + "/README.md");
  const std::regex image("\\]\\((notebooks/figures/[a-z0-9_]+\\.png)\\)");
  int images = 0;
  for (auto it = std::sregex_iterator(readme.begin(), readme.end(), image); it != std::sregex_iterator(); ++it, ++images) {
    INFO(it->str(1));
    CHECK(std::ifstream(source + "/" + it->str(1)).good());
  }
  CHECK(images >= 4);
  for (const char* name : {"bode", "verification", "tables", "simulation"}) {
    INFO(name);
    const auto notebook = nlohmann::json::parse(slurp(source + "/notebooks/" + name + ".ipynb"));
    for (const auto& cell : notebook["cells"]) {
      if (cell["cell_type"] != "code") continue;
      CHECK(cell["outputs"].empty());
      CHECK(cell["execution_count"].is_null());
    }
  }
}
