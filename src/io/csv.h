#pragma once
// A strict reader for numeric CSV files with one header line: the named columns as
// numbers, or std::invalid_argument naming the file, the row (file line number) and the
// column of the first problem.
#include <string>
#include <vector>

namespace heavekit::io {

// Columns in the order of `wanted`; every row must have the header's number of fields.
std::vector<std::vector<double>> read_csv_columns(const std::string& text, const std::string& file_name,
                                                  const std::vector<std::string>& wanted);

}  // namespace heavekit::io
