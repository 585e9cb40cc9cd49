#include "io/csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace heavekit::io {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields(1);
  for (char c : line) {
    if (c == ',') fields.emplace_back();
    else if (c != '\r') fields.back() += c;
  }
  for (auto& f : fields) {
    const auto b = f.find_first_not_of(" \t"), e = f.find_last_not_of(" \t");
    f = b == std::string::npos ? std::string() : f.substr(b, e - b + 1);
  }
  return fields;
}

}  // namespace

std::vector<std::vector<double>> read_csv_columns(const std::string& text, const std::string& file,
                                                  const std::vector<std::string>& wanted) {
  std::size_t pos = 0, line_number = 0;
  auto next_line = [&](std::string& line) {
    if (pos >= text.size()) return false;
    const std::size_t end = text.find('\n', pos);
    line = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    pos = end == std::string::npos ? text.size() : end + 1;
    ++line_number;
    return true;
  };
  std::string line;
  if (!next_line(line)) throw std::invalid_argument(file + ": empty file, expected a header line");
  const std::vector<std::string> header = split(line);
  std::vector<std::size_t> index;
  for (const auto& name : wanted) {
    std::size_t i = 0;
    while (i < header.size() && header[i] != name) ++i;
    if (i == header.size()) {
      std::string known;
      for (const auto& h : header) known += (known.empty() ? "'" : ", '") + h + "'";
      throw std::invalid_argument(file + ": no column '" + name + "' in the header (columns: " + known + ")");
    }
    index.push_back(i);
  }
  std::vector<std::vector<double>> columns(wanted.size());
  while (next_line(line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> fields = split(line);
    if (fields.size() != header.size())
      throw std::invalid_argument(file + ": row " + std::to_string(line_number) + " has " + std::to_string(fields.size()) +
                                  " fields, the header has " + std::to_string(header.size()));
    for (std::size_t c = 0; c < index.size(); ++c) {
      const std::string& cell = fields[index[c]];
      char* end = nullptr;
      errno = 0;
      const double value = std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(value))
        throw std::invalid_argument(file + ": row " + std::to_string(line_number) + ", column '" + wanted[c] + "': '" + cell +
                                    "' is not a finite number");
      columns[c].push_back(value);
    }
  }
  if (columns.empty() || columns[0].empty()) throw std::invalid_argument(file + ": no data rows after the header");
  return columns;
}

}  // namespace heavekit::io
