#pragma once
/// \file
/// \brief Locale-independent parsing of one decimal real number from text (URDF attributes and other
/// text inputs). Unlike strtod, hexadecimal ("0x10"), "inf"/"nan", trailing text and the C locale's
/// decimal comma are rejected; surrounding blanks and one leading '+' are accepted.

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <system_error>

namespace mcmotion {
namespace io {

/// \brief Parses `text` as a finite decimal real. Returns false and sets `why` (a reason for a
/// message) when the text is empty, not a decimal number, has trailing characters, or is out of the
/// range of double or not finite.
inline bool parse_finite_real(std::string_view text, double& value, std::string& why) {
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (!text.empty() && blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && blank(text.back())) text.remove_suffix(1);
  if (text.empty()) {
    why = "empty value";
    return false;
  }
  std::string_view digits = text;
  if (digits.front() == '+') digits.remove_prefix(1);
  const bool sign = !digits.empty() && digits.front() == '-';
  const std::string_view body = sign ? digits.substr(1) : digits;
  // from_chars would read "inf"/"nan" and the "0" of "0x10": a decimal number starts with a digit or '.'
  if (body.empty() || !((body.front() >= '0' && body.front() <= '9') || body.front() == '.')) {
    why = "not a decimal number";
    return false;
  }
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, value, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) {
    why = "out of the range of double";
    return false;
  }
  if (ec != std::errc() || ptr != end) {
    why = "not a decimal number";
    return false;
  }
  if (!std::isfinite(value)) {
    why = "not finite";
    return false;
  }
  return true;
}

}  // namespace io
}  // namespace mcmotion
