// The definitions of <mcmotion/spt/files.hpp> (the SPT study's library; the contracts are in the header).
#include <mcmotion/spt/files.hpp>

namespace mcmotion::spt {

std::string csv_quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

void write_json(const std::string& path, const nlohmann::json& j) {
  // Invalid UTF-8 in a string (a file name given on the command line) becomes U+FFFD instead of making
  // dump() throw, which once lost every summary of the study.
  mcmotion::io::write_file_atomically(path, j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

}  // namespace mcmotion::spt
