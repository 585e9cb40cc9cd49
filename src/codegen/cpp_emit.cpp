#include "codegen/cpp_emit.h"

#include <cstdio>

namespace heavekit::codegen {

std::string exact(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string exact_float(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(static_cast<float>(x)));
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s + "f";
}

void array(std::ostringstream& out, const char* name, const std::vector<double>& values, const char* comment,
           bool float_constants) {
  out << "// " << comment << "\n";
  out << "inline constexpr std::array<" << (float_constants ? "float" : "double") << ", " << values.size() << "> " << name << "{\n";
  for (std::size_t i = 0; i < values.size(); ++i)
    out << (i % 4 == 0 ? "    " : " ") << (float_constants ? exact_float(values[i]) : exact(values[i]))
        << (i + 1 < values.size() ? "," : "") << (i % 4 == 3 || i + 1 == values.size() ? "\n" : "");
  out << "};\n\n";
}

std::string c_string_literal(const std::string& text) {
  std::string out = "\"";
  for (char ch : text) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += (ch == '\n' ? ' ' : ch);
  }
  return out + "\"";
}

}  // namespace heavekit::codegen
