#pragma once
/// \file
/// \brief Writes a file atomically: a new temporary file of a unique name in the same folder (created
/// with O_EXCL, so a planted symbolic link is never followed and two writers never share it), written and
/// closed, then renamed over the target, so a reader never sees a half-written result and a process that
/// dies leaves the previous file intact (no fsync: power loss is not covered). A failed write (full disk,
/// missing folder) throws std::runtime_error naming the file and the reason, and leaves no temporary file
/// behind; a path with a NUL byte throws std::invalid_argument before anything is created.

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "read_file.hpp"

namespace mcmotion {
namespace io {

/// \brief Writes `content` to `path` atomically (see the file comment).
/// \param path the target file; its folder must exist. A symbolic link at `path` itself is replaced by
/// the file, never written through.
/// \param content the bytes to write
inline void write_file_atomically(const std::string& path, const std::string& content) {
  check_path(path, "write");
  // <path>.XXXXXX.tmp: unique, and still caught by the tests' search for stray *.tmp files.
  std::vector<char> name(path.begin(), path.end());
  const std::string suffix = ".XXXXXX.tmp";
  name.insert(name.end(), suffix.begin(), suffix.end());
  name.push_back('\0');
  const int fd = ::mkostemps(name.data(), 4, O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  const std::string tmp(name.data());
  auto fail = [&](const std::string& what, int err) {
    std::remove(tmp.c_str());
    throw std::runtime_error(what + (err ? std::string(": ") + std::strerror(err) : std::string()));
  };
  bool ok = ::fchmod(fd, 0644) == 0;
  int err = ok ? 0 : errno;
  for (std::size_t done = 0; ok && done < content.size();) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ok = false, err = n < 0 ? errno : ENOSPC;
    else done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && ok) ok = false, err = errno;
  if (!ok) fail("write failed for '" + path + "'", err);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot rename '" + tmp + "' to '" + path + "'", errno);
}

}  // namespace io
}  // namespace mcmotion
