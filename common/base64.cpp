// Base64 (RFC 4648), one codec for the whole program.
#include "common/base64.hpp"

#include <cstdint>

namespace upanel {

namespace {

constexpr std::string_view kBase64Alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

}  // namespace

void append_base64(std::string& out, const unsigned char* bytes, std::size_t size) {
  const std::size_t n = size;
  out.reserve(out.size() + (n + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= n; i += 3) {
    const std::uint32_t v = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8) | bytes[i + 2];
    out += kBase64Alphabet[(v >> 18) & 63];
    out += kBase64Alphabet[(v >> 12) & 63];
    out += kBase64Alphabet[(v >> 6) & 63];
    out += kBase64Alphabet[v & 63];
  }
  if (n - i == 1) {
    const std::uint32_t v = std::uint32_t{bytes[i]} << 16;
    out += kBase64Alphabet[(v >> 18) & 63];
    out += kBase64Alphabet[(v >> 12) & 63];
    out += "==";
  } else if (n - i == 2) {
    const std::uint32_t v = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8);
    out += kBase64Alphabet[(v >> 18) & 63];
    out += kBase64Alphabet[(v >> 12) & 63];
    out += kBase64Alphabet[(v >> 6) & 63];
    out += '=';
  }
}

std::string base64(std::string_view bytes) {
  std::string out;
  append_base64(out, reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
  return out;
}

namespace {

int base64_value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

}  // namespace

bool decode_base64(std::string_view text, std::vector<unsigned char>& out) {
  out.clear();
  out.reserve(text.size() / 4 * 3);
  char quantum[4];
  int filled = 0;
  for (const char c : text) {
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    quantum[filled++] = c;
    if (filled < 4) continue;
    filled = 0;
    const int a = base64_value(quantum[0]);
    const int b = base64_value(quantum[1]);
    if (a < 0 || b < 0) return false;
    out.push_back(static_cast<unsigned char>((a << 2) | (b >> 4)));
    if (quantum[2] == '=') {
      if (quantum[3] != '=') return false;
      continue;
    }
    const int c2 = base64_value(quantum[2]);
    if (c2 < 0) return false;
    out.push_back(static_cast<unsigned char>(((b & 15) << 4) | (c2 >> 2)));
    if (quantum[3] == '=') continue;
    const int d = base64_value(quantum[3]);
    if (d < 0) return false;
    out.push_back(static_cast<unsigned char>(((c2 & 3) << 6) | d));
  }
  return filled == 0;
}

}  // namespace upanel
