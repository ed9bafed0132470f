#include "common/error.hpp"

#include <sstream>

namespace hale {
namespace {

// Length of the valid UTF-8 sequence starting at text[i], or 0.
std::size_t utf8_length(const std::string& text, std::size_t i) {
  const auto lead = static_cast<unsigned char>(text[i]);
  const std::size_t n = lead >= 0xf0 && lead < 0xf5 ? 4 : lead >= 0xe0 ? 3 : lead >= 0xc2 ? 2 : 0;
  if (n == 0 || i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((static_cast<unsigned char>(text[i + k]) & 0xc0) != 0x80) return 0;
  return n;
}

// Bytes from a corrupt or binary file would reach the terminal as control sequences: control
// characters (other than newline and tab) and bytes that are not UTF-8 are shown as \xHH.
std::string printable(const std::string& text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if ((byte >= 0x20 && byte < 0x7f) || byte == '\n' || byte == '\t') {
      out += text[i];
      continue;
    }
    if (const std::size_t n = byte >= 0x80 ? utf8_length(text, i) : 0; n > 0) {
      out.append(text, i, n);
      i += n - 1;
      continue;
    }
    out += "\\x";
    out += kHex[byte >> 4];
    out += kHex[byte & 0xf];
  }
  return out;
}

std::string compose(const std::string& file, const std::string& key, const std::string& value,
                    const std::string& expected, int line, const char* noun) {
  // ostringstream rather than string concatenation: GCC 12 reports a false -Wrestrict there.
  std::ostringstream msg;
  msg << (file.empty() ? std::string("<input>") : file);
  if (line >= 0) msg << ':' << line;
  if (!key.empty()) msg << ": " << noun << " '" << key << '\'';
  if (!value.empty()) msg << ": got '" << printable(value) << '\'';
  if (!expected.empty()) msg << ", expected " << expected;
  return msg.str();
}
}  // namespace

InputError::InputError(std::string file, std::string key, std::string value, std::string expected,
                       int line)
    : InputError(std::move(file), std::move(key), std::move(value), std::move(expected), line,
                 "key") {}

InputError::InputError(std::string file, std::string key, std::string value, std::string expected,
                       int line, const char* noun)
    : std::runtime_error(printable(compose(file, key, value, expected, line, noun))),
      file_(std::move(file)),
      key_(std::move(key)) {}

InputError InputError::in_variable(std::string file, std::string variable, std::string value,
                                   std::string expected) {
  return {std::move(file), std::move(variable), std::move(value), std::move(expected), -1,
          "variable"};
}

InputError::InputError(const std::string& message) : std::runtime_error(printable(message)) {}

}  // namespace hale
