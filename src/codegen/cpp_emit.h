#pragma once
// The generated headers' building blocks: exact doubles, constexpr arrays, string literals.
#include <sstream>
#include <string>
#include <vector>

namespace heavekit::codegen {

std::string exact(double x);  // %.17g, always with a decimal point or exponent
// float_constants: std::array<float, n> of %.9g literals (round-trip exact for float).
void array(std::ostringstream& out, const char* name, const std::vector<double>& values, const char* comment,
           bool float_constants = false);
std::string c_string_literal(const std::string& text);

}  // namespace heavekit::codegen
