#pragma once
/// XML text escaping, shared by the XDMF sidecars (sph/io) and the verification report's JUnit XML.
#include <string>
#include <string_view>

namespace sph::io {

/// `s` with the five XML special characters replaced by their entities, safe in text and in attribute values.
inline std::string xml_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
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
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace sph::io
