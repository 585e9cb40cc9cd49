// The documentation against the program: every option of every subcommand appears in the
// README, the README's console examples print what they show, the figures the README shows
// exist, and notebooks are committed without outputs.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>
#include <vector>

#include "test_support.h"

using heavekit::test::run_cli;

namespace {
const std::string source = HEAVEKIT_SOURCE_DIR;
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Every "--name" (lowercase letters, digits and dashes) in a help text.
std::set<std::string> long_options(const std::string& text) {
  std::set<std::string> out;
  for (std::size_t at = text.find("--"); at != std::string::npos; at = text.find("--", at + 2)) {
    std::size_t end = at + 2;
    while (end < text.size() && (std::islower(static_cast<unsigned char>(text[end])) || std::isdigit(static_cast<unsigned char>(text[end])) || text[end] == '-')) ++end;
    if (end > at + 2 && (at == 0 || text[at - 1] != '-')) out.insert(text.substr(at, end - at));
  }
  return out;
}

// The targets of every Markdown image link "](notebooks/figures/....png)".
std::vector<std::string> figure_links(const std::string& text) {
  std::vector<std::string> out;
  const std::string open = "](notebooks/figures/";
  for (std::size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
    const std::size_t end = text.find(')', at);
    if (end != std::string::npos) out.push_back(text.substr(at + 2, end - at - 2));
  }
  return out;
}

struct ConsoleExample {
  std::string args;                 // after "$ build/bin/heavekit "
  std::vector<std::string> lines;   // what it shows, "..." (elided) left out
};

// Every ```console block that runs build/bin/heavekit.
std::vector<ConsoleExample> console_examples(const std::string& text) {
  std::vector<ConsoleExample> out;
  const std::string open = "```console\n$ build/bin/heavekit ";
  for (std::size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
    const std::size_t end = text.find("```", at + open.size());
    std::istringstream block(text.substr(at + open.size(), end - at - open.size()));
    ConsoleExample e;
    std::getline(block, e.args);
    for (std::string line; std::getline(block, line);)
      if (line != "...") e.lines.push_back(line);
    out.push_back(e);
  }
  return out;
}

// Trailing blanks dropped, and a run's own timing, "(0.851 s)", made neutral. (No
// std::regex: GCC 12's -Wmaybe-uninitialized fires inside it under the sanitizer build.)
std::string normalized(std::string line) {
  while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
  for (std::size_t at = line.find('('); at != std::string::npos; at = line.find('(', at + 1)) {
    std::size_t end = at + 1;
    while (end < line.size() && (std::isdigit(static_cast<unsigned char>(line[end])) || line[end] == '.')) ++end;
    if (end > at + 1 && line.compare(end, 3, " s)") == 0) line.replace(at, end + 3 - at, "(t s)");
  }
  return line;
}

std::vector<std::string> tokens(const std::string& line) {
  std::vector<std::string> out;
  std::string token;
  for (const char c : line + " ") {
    if (std::isspace(static_cast<unsigned char>(c)) || std::string("/;,={}:\"()[]").find(c) != std::string::npos) {
      if (!token.empty()) out.push_back(token);
      token.clear();
    } else {
      token += c;
    }
  }
  return out;
}

// A shown line against a printed one: the same words, and each number within rounding of
// another machine's libm (2 units of its last digit, or 2 %), so that a stale example
// fails and a last-bit difference does not.
bool same_within_rounding(const std::string& shown, const std::string& printed) {
  const std::vector<std::string> a = tokens(normalized(shown)), b = tokens(normalized(printed));
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char* end_a = nullptr;
    char* end_b = nullptr;
    const double x = std::strtod(a[i].c_str(), &end_a), y = std::strtod(b[i].c_str(), &end_b);
    if (*end_a != '\0' || *end_b != '\0' || a[i].empty()) {
      if (a[i] != b[i]) return false;
      continue;
    }
    const std::size_t dot = a[i].find('.');
    const std::size_t exponent = a[i].find_first_of("eE");
    const int decimals = dot == std::string::npos ? 0 : int((exponent == std::string::npos ? a[i].size() : exponent) - dot - 1);
    const double unit = exponent == std::string::npos ? std::pow(10.0, -decimals) : 0.0;
    if (!(std::fabs(x - y) <= std::max(2.0 * unit, 0.02 * std::fabs(x)))) return false;
  }
  return true;
}
}  // namespace

TEST_CASE("every long option of every subcommand's --help is in the README") {
  const std::string readme = slurp(source + "/README.md");
  REQUIRE_FALSE(readme.empty());
  for (const char* sub : {"variance", "response", "verify", "optimize", "sweep", "merge", "lookup", "simulate", "replay", "limit"}) {
    const auto help = run_cli(std::string(sub) + " --help");
    REQUIRE(help.exit_code == 0);
    const std::set<std::string> options = long_options(help.out);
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
  const auto images = figure_links(readme);
  for (const auto& image : images) {
    INFO(image);
    CHECK(std::ifstream(source + "/" + image).good());
  }
  CHECK(images.size() >= 4);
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

#ifndef HEAVEKIT_SANITIZED  // a simulated hour: seconds here, minutes under the sanitizers
// Drake's habit: the README's examples are tests. A change that moves what a command prints
// fails here until the README shows it (its paper-table1 block had kept the table from
// before the power-on correction: settling times of 704-795 s, now 125-314 s).
TEST_CASE("the README's console examples print what the README shows") {
  CHECK(same_within_rounding("pole_zero  215  0.0622 1.494/0.416/3221; (0.851 s)", "pole_zero 215 0.0623 1.494/0.416/3221; (1.2 s)"));
  CHECK_FALSE(same_within_rounding("pole_zero 704 0.0648", "pole_zero 215 0.0622"));
  CHECK_FALSE(same_within_rounding("pole_zero 0.0622", "zero_displacement 0.0622"));
  const auto examples = console_examples(slurp(source + "/README.md"));
  CHECK(examples.size() >= 4);
  for (const ConsoleExample& e : examples) {
    INFO("heavekit " << e.args);
    const auto r = run_cli(e.args, source);
    REQUIRE(r.exit_code == 0);
    std::vector<std::string> printed;
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);) printed.push_back(line);
    for (const std::string& line : e.lines) {
      INFO(line);
      CHECK(std::any_of(printed.begin(), printed.end(), [&](const std::string& p) { return same_within_rounding(line, p); }));
    }
  }
}
#endif
