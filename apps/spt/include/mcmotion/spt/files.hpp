#pragma once
// The study's file formats shared by the study and the sweeps: JSON written atomically, CSV fields, and
// the folder locks (flock) that keep two processes from writing one study or case.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <mcmotion/io/atomic_file.hpp>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace mcmotion::spt {

/// A CSV field in quotes, inner quotes doubled (RFC 4180).
std::string csv_quoted(const std::string& s);

void write_json(const std::string& path, const nlohmann::json& j);

/// An exclusive lock on a file (flock, released when the descriptor closes, also when the process dies).
class FileLock {
 public:
  /// Locks `path` (created if needed); `wait` false: returns unlocked when another process holds it.
  FileLock(const std::string& path, bool wait) {
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot open the lock file '" + path + "': " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | (wait ? 0 : LOCK_NB)) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~FileLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  bool locked() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

}  // namespace mcmotion::spt
