#include "io/parse.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace heavekit::io {
namespace {
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}
}  // namespace

double parse_number(const std::string& raw, const std::string& field) {
  const std::string text = trim(raw);
  if (text.empty()) throw std::invalid_argument(field + ": expected a number, got an empty value");
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size())
    throw std::invalid_argument(field + ": '" + raw + "' is not a number");
  if (!std::isfinite(value) || errno == ERANGE)
    throw std::invalid_argument(field + ": '" + raw + "' is not a finite number");
  return value;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& field) {
  std::vector<double> out;
  if (trim(text).empty()) throw std::invalid_argument(field + ": expected comma-separated numbers, got nothing");
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    out.push_back(parse_number(item, field + "[" + std::to_string(out.size()) + "]"));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace heavekit::io
