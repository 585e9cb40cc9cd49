#pragma once
// Writes a whole file or nothing: content goes to a temporary file in the same folder,
// is flushed and fsync'ed, then renamed over the target. A reader never sees half a file,
// and a failure leaves any existing target byte-identical.
#include <string>

namespace heavekit::io {

// Throws std::runtime_error (with the path and the reason) on any failure.
void write_file_atomically(const std::string& path, const std::string& content);
std::string read_file(const std::string& path);  // throws std::invalid_argument if unreadable

}  // namespace heavekit::io
