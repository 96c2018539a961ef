// libFuzzer harness: the sweep-file reader (spec_from_text) and the case expansion on any bytes. Bad input
// must end in std::invalid_argument; an accepted sweep of at most 64 cases expands into cases with unique,
// file-safe names and validated configurations. A "base" path is read relative to an empty temporary
// folder (io::read_regular_file: only bounded regular files).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

#include <mcmotion/spt/sweep.hpp>

namespace spt = mcmotion::spt;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  spt::sweep::Spec s;
  try {
    s = spt::sweep::spec_from_text(text, "fuzz", "/nonexistent-mcmotion-fuzz");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  const std::size_t n = spt::sweep::case_count(s);
  if (n == 0) std::abort();
  if (n > 64) return 0;  // bounded work per input
  std::vector<spt::sweep::Case> cases;
  try {
    cases = spt::sweep::expand(s, 64, false);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  std::set<std::string> names;
  for (const auto& c : cases) {
    const bool safe = !c.name.empty() && c.name.size() <= spt::sweep::kMaxNameLength &&
                      c.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-") ==
                          std::string::npos;
    if (!safe || !names.insert(c.name).second) {
      std::fprintf(stderr, "case name '%s' is not file-safe or not unique\n", c.name.c_str());
      std::abort();
    }
  }
  return 0;
}
