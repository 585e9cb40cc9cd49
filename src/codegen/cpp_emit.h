#pragma once
// The generated headers' building blocks: exact doubles, constexpr arrays, string literals.
#include <sstream>
#include <string>
#include <vector>

namespace heavekit::codegen {

std::string exact(double x);  // %.17g, always with a decimal point or exponent
void array(std::ostringstream& out, const char* name, const std::vector<double>& values, const char* comment);
std::string c_string_literal(const std::string& text);

}  // namespace heavekit::codegen
