// Every bad input in tests/data/bad_inputs.tsv against the CLI: the exit status, a message
// that names the problem, every existing output left byte-identical, and no temporary
// file left behind. The same table is in docs/hardening.md (checked below).
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {
const std::string source = HEAVEKIT_SOURCE_DIR;

struct Case {
  std::string id, prefix, arguments, expect, what;
  int exit = 0;
};

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> fields(1);
  for (char c : line) {
    if (c == '\t') fields.emplace_back();
    else fields.back() += c;
  }
  return fields;
}

std::vector<Case> cases() {
  std::ifstream in(source + "/tests/data/bad_inputs.tsv");
  std::vector<Case> out;
  bool header = true;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    const auto f = split_tabs(line);
    REQUIRE(f.size() == 6);
    out.push_back({f[0], f[1], f[2], f[4], f[5], std::stoi(f[3])});
  }
  return out;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string substitute(std::string text, const std::string& key, const std::string& value) {
  for (auto at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size())) text.replace(at, key.size(), value);
  return text;
}

struct Result {
  int exit = -1;
  std::string output;  // stdout and stderr
};

Result run(const std::string& prefix, const std::string& arguments) {
  const std::string command = "cd '" + source + "' && " + prefix + " " + HEAVEKIT_BINARY + " " + arguments + " 2>&1";
  Result r;
  FILE* pipe = ::popen(("bash -c \"" + substitute(command, "\"", "\\\"") + "\"").c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) r.output.append(buffer, n);
  const int status = ::pclose(pipe);
  r.exit = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}
}  // namespace

TEST_CASE("every bad input: a clear message, the documented exit status, nothing lost, no debris") {
  const fs::path work = fs::temp_directory_path() / "heavekit_bad_inputs";
  fs::remove_all(work);
  fs::create_directories(work / "tables");
  const fs::path keep = work / "keep.txt", header = work / "tables" / "heave_tables.hpp", json = work / "tables" / "heave_tables.json";
  const auto all = cases();
  CHECK(all.size() >= 40);
  for (const Case& c : all) {
    INFO(c.id << ": " << c.what << "\n  heavekit " << c.arguments);
    std::ofstream(keep) << "good content\n";
    std::ofstream(header) << "// good header\n";
    std::ofstream(json) << "{\"good\": true}\n";
    std::string arguments = substitute(c.arguments, "{data}", "tests/data/bad_inputs");
    arguments = substitute(substitute(arguments, "{keep}", keep.string()), "{dir}", (work / "tables").string());
    const Result r = run(c.prefix, arguments);
    INFO("output: " << r.output);
    CHECK(r.exit == c.exit);
    CHECK(r.output.find(c.expect) != std::string::npos);
    CHECK(slurp(keep) == "good content\n");
    CHECK(slurp(header) == "// good header\n");
    CHECK(slurp(json) == "{\"good\": true}\n");
    for (const auto& entry : fs::recursive_directory_iterator(work)) CHECK(entry.path().string().find(".tmp.") == std::string::npos);
  }
  fs::remove_all(work);
}

TEST_CASE("docs/hardening.md lists every bad input of the table") {
  const std::string docs = slurp(source + "/docs/hardening.md");
  for (const Case& c : cases()) {
    INFO(c.id);
    CHECK(docs.find("`" + c.id + "`") != std::string::npos);
  }
}

// Release only: under the sanitizers its three sweeps take 80 s and test no memory path the
// others do not (signal handling and atomic writes are the same code in both builds).
#ifndef HEAVEKIT_SANITIZED
TEST_CASE("a sweep interrupted mid-way and run again writes the same files as an uninterrupted run") {
  const fs::path work = fs::temp_directory_path() / "heavekit_interrupted_sweep";
  fs::remove_all(work);
  fs::create_directories(work / "once");
  fs::create_directories(work / "again");
  const std::string config = "tests/data/bad_inputs/small.json";
  REQUIRE(run("", "sweep --quiet --config " + config + " --out " + (work / "once").string()).exit == 0);
  const Result interrupted = run("timeout --preserve-status -s INT 0.4", "sweep --quiet --config " + config + " --out " + (work / "again").string() + " --jobs 1");
  CHECK(interrupted.exit == 130);
  CHECK(fs::is_empty(work / "again"));
  REQUIRE(run("", "sweep --quiet --config " + config + " --out " + (work / "again").string()).exit == 0);
  for (const char* name : {"heave_tables.hpp", "heave_tables.json"}) {
    INFO(name);
    CHECK(slurp(work / "once" / name) == slurp(work / "again" / name));
  }
  fs::remove_all(work);
}
#endif
