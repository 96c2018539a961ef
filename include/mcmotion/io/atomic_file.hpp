#pragma once
/// \file
/// \brief Writes a file atomically: a temporary file in the same folder, flushed and closed, then renamed
/// over the target, so a reader never sees a half-written result and a crash leaves the previous file
/// intact. A failed write (full disk, missing folder) throws std::runtime_error naming the file and the
/// reason, and leaves no temporary file behind.

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

namespace mcmotion {
namespace io {

inline void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  auto fail = [&](const std::string& what) {
    const std::string reason = errno ? std::string(": ") + std::strerror(errno) : std::string();
    std::remove(tmp.c_str());
    throw std::runtime_error(what + reason);
  };
  errno = 0;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail("cannot write '" + tmp + "'");
    out << content;
    out.flush();
    if (!out) fail("write failed for '" + path + "'");
    out.close();
    if (!out) fail("write failed for '" + path + "'");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot rename '" + tmp + "' to '" + path + "'");
}

}  // namespace io
}  // namespace mcmotion
