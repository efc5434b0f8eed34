// Base64 (RFC 4648, standard alphabet, padded): the VTK XML binary arrays and the report's
// embedded files.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace upanel {

/// Appends the base64 text of `size` bytes at `bytes` to `out`.
void append_base64(std::string& out, const unsigned char* bytes, std::size_t size);

/// The base64 text of `bytes`.
[[nodiscard]] std::string base64(std::string_view bytes);

/// Decodes base64 into `out`, ignoring whitespace. Padding may also occur mid-text: some
/// writers encode VTK's byte-count header and the data as two separately padded streams, so a
/// padded quantum ends its stream and decoding goes on. False for malformed text.
[[nodiscard]] bool decode_base64(std::string_view text, std::vector<unsigned char>& out);

}  // namespace upanel
