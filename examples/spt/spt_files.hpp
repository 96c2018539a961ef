#pragma once
// The study's file formats shared by the study and the sweeps: JSON written atomically, CSV fields.
#include <mcmotion/io/atomic_file.hpp>
#include <nlohmann/json.hpp>

#include <string>

namespace spt {

/// A CSV field in quotes, inner quotes doubled (RFC 4180).
inline std::string csv_quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

inline void write_json(const std::string& path, const nlohmann::json& j) {
  // Invalid UTF-8 in a string (a file name given on the command line) becomes U+FFFD instead of making
  // dump() throw, which once lost every summary of the study.
  mcmotion::io::write_file_atomically(path, j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

}  // namespace spt
