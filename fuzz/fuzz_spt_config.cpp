// libFuzzer harness: the SPT configuration reader (parse_json_text + config_from_json + validate) on any
// bytes. Bad input must end in std::invalid_argument; anything else (another exception, a crash, a
// sanitizer report, a leak) is a bug. An accepted configuration must survive config_to_json -> text ->
// config_from_text unchanged (the round trip the study relies on: config_used.json reruns the study).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <mcmotion/spt/config.hpp>

namespace spt = mcmotion::spt;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  spt::Config c;
  try {
    c = spt::config_from_text(text, "fuzz");
  } catch (const std::invalid_argument&) {
    return 0;  // a clear error: what bad input must give
  }
  const std::string written = spt::config_to_json(c).dump();
  spt::Config back;
  try {
    back = spt::config_from_text(written, "round trip");
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "accepted config fails its own round trip: %s\n%s\n", e.what(), written.c_str());
    std::abort();
  }
  if (spt::config_to_json(back).dump() != written) {
    std::fprintf(stderr, "round trip changed the config:\n%s\n%s\n", written.c_str(),
                 spt::config_to_json(back).dump().c_str());
    std::abort();
  }
  return 0;
}
