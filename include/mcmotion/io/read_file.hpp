#pragma once
/// \file
/// \brief Reading input files as a trusted tool does: the path is checked (no embedded NUL byte, which
/// would silently name another file), only a regular file is read (a FIFO, a device such as /dev/zero or
/// a folder is refused before any read), and never more than a stated number of bytes.

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

namespace mcmotion {
namespace io {

/// Default cap on an input file: far above any model, configuration or solution file we write.
constexpr std::int64_t kMaxInputBytes = std::int64_t(64) << 20;  // 64 MiB

/// \brief Throws std::invalid_argument when `path` is empty or holds a NUL byte (the C library would read
/// it only up to that byte, so another file would be opened or written).
/// \param path the file name as given
/// \param what names the file in the message ("urdf", "spt config", ...)
inline void check_path(const std::string& path, const std::string& what) {
  if (path.empty()) throw std::invalid_argument(what + ": the file name is empty");
  if (path.find('\0') != std::string::npos)
    throw std::invalid_argument(what + ": the file name '" + path.substr(0, path.find('\0')) +
                                "\\0...' has an embedded NUL byte");
}

/// \brief The whole content of a regular file of at most `max_bytes` bytes.
/// \param path file name (symbolic links are followed)
/// \param what names the file in the messages
/// \param max_bytes largest accepted size, in bytes
/// \return the file's bytes
/// \throws std::invalid_argument naming the file and the reason: a bad path, missing, not a regular file,
/// larger than `max_bytes`, unreadable.
inline std::string read_regular_file(const std::string& path, const std::string& what,
                                     std::int64_t max_bytes = kMaxInputBytes) {
  check_path(path, what);
  // O_NONBLOCK: opening a FIFO must not wait for a writer; the type check below then refuses it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw std::invalid_argument(what + ": cannot open '" + path + "': " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw std::invalid_argument(what + ": cannot read '" + path + "': " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw std::invalid_argument(what + ": '" + path + "' is a folder");
  if (!S_ISREG(st.st_mode))
    throw std::invalid_argument(what + ": '" + path + "' is not a regular file (a device, FIFO or socket)");
  auto too_big = [&] {
    return std::invalid_argument(what + ": '" + path + "' is larger than " + std::to_string(max_bytes) + " bytes");
  };
  if (st.st_size > max_bytes) throw too_big();
  std::string out;
  out.reserve(static_cast<std::size_t>(st.st_size));
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::invalid_argument(what + ": cannot read '" + path + "': " + std::strerror(errno));
    }
    if (n == 0) break;
    out.append(buf, static_cast<std::size_t>(n));
    if (static_cast<std::int64_t>(out.size()) > max_bytes) throw too_big();  // it grew while read
  }
  return out;
}

}  // namespace io
}  // namespace mcmotion
