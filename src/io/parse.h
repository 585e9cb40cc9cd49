#pragma once
// Strict parsing of user-supplied numbers: the whole text must be one finite number.
// Errors are std::invalid_argument naming the field and the offending text.
#include <string>
#include <vector>

namespace heavekit::io {

double parse_number(const std::string& text, const std::string& field);
// "1,2.5,-3" -> {1, 2.5, -3}; empty items, trailing commas, NaN and Inf are rejected.
std::vector<double> parse_number_list(const std::string& text, const std::string& field);

}  // namespace heavekit::io
