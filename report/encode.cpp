// Base64, data URIs and inline-script safety for the self-contained report.
#include "report/encode.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/base64.hpp"
#include "common/file_io.hpp"
#include "report/errors.hpp"

namespace upanel::report {

std::string mime_type(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".mp4" || ext == ".m4v") return "video/mp4";
  if (ext == ".webm") return "video/webm";
  if (ext == ".avi") return "video/x-msvideo";
  if (ext == ".csv") return "text/csv";
  return "application/octet-stream";
}

std::string data_uri(const std::string& path) {
  return "data:" + mime_type(path) + ";base64," + base64(read_file(path));
}

std::string inline_json(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (const char ch : json) {
    if (ch == '<')
      out += "\\u003c";
    else
      out += ch;
  }
  return out;
}

const std::string& checked_inline_script(const std::string& source, const std::string& what) {
  std::string lower = source;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (lower.find("</script") != std::string::npos || lower.find("<!--") != std::string::npos)
    throw ReportIoError(what + ": contains \"</script\" or \"<!--\" and cannot be inlined in a <script> element");
  return source;
}

}  // namespace upanel::report
