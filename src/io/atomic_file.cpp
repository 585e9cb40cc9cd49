#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace heavekit::io {
namespace {

// The temporary files being written, for remove_pending_temporary().
constexpr std::size_t kMaxPending = 8, kMaxPath = 4096;
char pending[kMaxPending][kMaxPath] = {};
volatile std::sig_atomic_t pending_count = 0;

class Temporaries {
 public:
  ~Temporaries() {
    for (const auto& t : paths_)
      if (!t.empty()) ::unlink(t.c_str());  // those not renamed: after a failure
    pending_count = 0;
  }
  void add(const std::string& path) {
    paths_.push_back(path);
    if (pending_count < static_cast<std::sig_atomic_t>(kMaxPending) && path.size() < kMaxPath) {
      std::memcpy(pending[pending_count], path.c_str(), path.size() + 1);
      pending_count = pending_count + 1;
    }
  }
  const std::string& path(std::size_t i) const { return paths_[i]; }
  void renamed(std::size_t i) { paths_[i].clear(); }

 private:
  std::vector<std::string> paths_;
};

[[noreturn]] void fail(const std::string& path, const std::string& what, int error) {
  throw OutputError("cannot write '" + path + "': " + what + ": " + std::strerror(error));
}

void write_temporary(const std::string& path, const std::string& content, Temporaries& temporaries) {
  std::string tmp = path + ".tmp.XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) fail(path, "cannot create a temporary file", errno);
  temporaries.add(tmp);
  ::fchmod(fd, 0644);
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      fail(path, "write", error);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    fail(path, "fsync", error);
  }
  if (::close(fd) != 0) fail(path, "close", errno);
}

}  // namespace

void remove_pending_temporary() noexcept {
  for (std::sig_atomic_t i = 0; i < pending_count; ++i) ::unlink(pending[i]);
}

void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files) {
  Temporaries temporaries;
  for (const auto& [path, content] : files) write_temporary(path, content, temporaries);
  // Every file is complete on disk; only now does any target change.
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (::rename(temporaries.path(i).c_str(), files[i].first.c_str()) != 0) fail(files[i].first, "rename", errno);
    temporaries.renamed(i);
  }
}

void write_file_atomically(const std::string& path, const std::string& content) { write_files_atomically({{path, content}}); }

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read '" + path + "'");
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

}  // namespace heavekit::io
