#pragma once
// Writes a whole file or nothing: content goes to a temporary file in the same folder,
// is flushed and fsync'ed, then renamed over the target. A reader never sees half a file,
// and a failure leaves any existing target byte-identical.
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace heavekit::io {

// Throws OutputError (with the path and the reason) on any failure.
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
void write_file_atomically(const std::string& path, const std::string& content);
// Several files, all or none: every temporary is written and fsync'ed before the first
// rename, so a full disk or a size limit leaves every target as it was.
void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files);

// Async-signal-safe: removes the temporary file of a write in progress, if any (for a
// SIGINT/SIGTERM handler, so that an interrupted run leaves no debris either).
void remove_pending_temporary() noexcept;
std::string read_file(const std::string& path);  // throws std::invalid_argument if unreadable

}  // namespace heavekit::io
