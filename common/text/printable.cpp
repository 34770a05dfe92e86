#include "printable.h"

#include <cstddef>
#include <cstdint>

namespace comap::text {
namespace {

// The length of the well-formed UTF-8 sequence starting at text[i], with its code point;
// 0 when the bytes there are not one (Unicode Table 3-7: the lead byte sets the length and
// the range of the second byte, every further byte is 80..BF).
std::size_t sequence_at(std::string_view text, std::size_t i, char32_t& code_point) {
  const auto byte = [&](std::size_t k) { return static_cast<std::uint8_t>(text[i + k]); };
  const std::uint8_t lead = byte(0);
  if (lead < 0x80) {
    code_point = lead;
    return 1;
  }
  std::size_t length = 0;
  std::uint8_t second_min = 0x80, second_max = 0xBF;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) second_min = 0xA0;  // no overlong form
    if (lead == 0xED) second_max = 0x9F;  // no surrogate
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) second_min = 0x90;  // no overlong form
    if (lead == 0xF4) second_max = 0x8F;  // nothing above U+10FFFF
  } else {
    return 0;  // a continuation byte, C0, C1 (overlong) or F5..FF
  }
  if (text.size() - i < length) return 0;
  if (byte(1) < second_min || byte(1) > second_max) return 0;
  for (std::size_t k = 2; k < length; ++k)
    if (byte(k) < 0x80 || byte(k) > 0xBF) return 0;
  char32_t cp = lead & (0x7F >> length);
  for (std::size_t k = 1; k < length; ++k) cp = (cp << 6) | (byte(k) & 0x3F);
  code_point = cp;
  return length;
}

bool is_control(char32_t code_point) {
  return code_point < 0x20 || (code_point >= 0x7F && code_point <= 0x9F);
}

void append_hex_byte(std::string& out, char byte) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  const auto b = static_cast<std::uint8_t>(byte);
  out += "\\x";
  out += kHex[b >> 4];
  out += kHex[b & 0x0F];
}

}  // namespace

bool is_valid_utf8(std::string_view text) {
  char32_t code_point = 0;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = sequence_at(text, i, code_point);
    if (length == 0) return false;
    i += length;
  }
  return true;
}

bool is_printable_utf8(std::string_view text) {
  char32_t code_point = 0;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = sequence_at(text, i, code_point);
    if (length == 0 || is_control(code_point)) return false;
    i += length;
  }
  return true;
}

std::string escape_for_display(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  char32_t code_point = 0;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = sequence_at(text, i, code_point);
    if (length == 0) {  // one ill-formed byte; the next may start a good sequence
      append_hex_byte(out, text[i]);
      ++i;
      continue;
    }
    if (is_control(code_point)) {
      for (std::size_t k = 0; k < length; ++k) append_hex_byte(out, text[i + k]);
    } else if (code_point == '\\') {
      out += "\\\\";
    } else {
      out.append(text.substr(i, length));
    }
    i += length;
  }
  return out;
}

}  // namespace comap::text
