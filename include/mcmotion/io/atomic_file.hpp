#pragma once
/// \file
/// \brief Writes a file atomically: a temporary file in the same folder, flushed, then renamed over the
/// target, so a reader never sees a half-written result and a crash leaves the previous file intact.

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

namespace mcmotion {
namespace io {

inline void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + tmp + "'");
    out << content;
    if (!out.flush()) throw std::runtime_error("write failed for '" + tmp + "'");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "'");
  }
}

}  // namespace io
}  // namespace mcmotion
