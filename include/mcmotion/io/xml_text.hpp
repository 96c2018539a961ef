#pragma once
/// \file
/// \brief Text for the XML files mcmotion writes (URDF, MJCF): numbers that read back to the same double
/// whatever the locale, and names escaped as attribute values.

#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>

namespace mcmotion {
namespace io {

/// A double in 17 significant digits (round trip), the C locale, never "-0".
inline std::string xml_number(double x) {
  if (x == 0.0) x = 0.0;
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(17);
  s << x;
  return s.str();
}

/// `name` as an XML attribute value; a control character other than tab, LF, CR (which XML cannot hold)
/// throws std::invalid_argument prefixed by `format` ("urdf", "mjcf").
inline std::string xml_attribute(const std::string& name, const char* format) {
  std::string out;
  for (const char c : name) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      case '\t':
        out += "&#9;";
        break;
      case '\n':
        out += "&#10;";
        break;
      case '\r':
        out += "&#13;";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20)
          throw std::invalid_argument(std::string(format) + ": name '" + name +
                                      "' has a control character, which XML cannot hold");
        out += c;
    }
  }
  return out;
}

}  // namespace io
}  // namespace mcmotion
