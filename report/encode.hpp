// Embedding files in one HTML page: base64, data URIs, MIME types, safe inline scripts.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "common/base64.hpp"

namespace upanel::report {

/// MIME type from a file name's extension: .png image/png, .jpg image/jpeg, .mp4 video/mp4,
/// .webm video/webm, .avi video/x-msvideo, .csv text/csv; "application/octet-stream" otherwise.
[[nodiscard]] std::string mime_type(const std::string& path);

/// "data:MIME;base64,..." of the whole file. Throws IoError when it cannot be read.
[[nodiscard]] std::string data_uri(const std::string& path);

/// Text safe inside <script>...</script>: "</script" and "<!--" cannot end or confuse the
/// element. For JSON text it rewrites '<' as \u003c (valid in JSON strings, the only place
/// '<' occurs in JSON); for JavaScript sources it refuses (throws ReportIoError naming
/// `what`) when either sequence occurs, since rewriting code could change it.
[[nodiscard]] std::string inline_json(const std::string& json);
[[nodiscard]] const std::string& checked_inline_script(const std::string& source, const std::string& what);

}  // namespace upanel::report
