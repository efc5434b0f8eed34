// Headless Chromium driven over the DevTools protocol (--remote-debugging-pipe): opens a page,
// collects JavaScript errors, console errors and failed or external requests, runs a probe
// script and takes full-page screenshots (screen and print media) and a PDF.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace upanel::testing {

/// How the browser is started and what is captured.
struct BrowserOptions {
  std::string chromium = "/usr/bin/chromium";
  std::string work_dir;           ///< a fresh user-data directory is made in here
  int width = 1280;               ///< [CSS px] viewport width (a laptop screen)
  int height = 800;               ///< [CSS px] viewport height before the full-page capture
  double timeout_seconds = 60.0;  ///< for the whole session
  std::string screenshot;         ///< full-page PNG (screen media); "" = none
  std::string print_screenshot;   ///< full-page PNG with print media at A4 width; "" = none
  std::string pdf;                ///< Page.printToPDF output (A4); "" = none
};

/// What happened while the page was open.
struct BrowserResult {
  std::vector<std::string> errors;    ///< exceptions, console errors, failed loads, external requests
  std::vector<std::string> warnings;  ///< console warnings (informational)
  std::vector<std::string> requests;  ///< every URL the page requested
  nlohmann::json probe;               ///< value the probe expression resolved to
  std::string log;                    ///< Chromium's stderr (for failure messages)
};

/// Opens `url`, waits for the load event, evaluates `probe_expression` (a JavaScript
/// expression that may return a Promise; its JSON value is returned), then captures.
/// `init_script` runs before any page script (e.g. error hooks). Throws std::runtime_error
/// when Chromium cannot be started or does not answer in time.
[[nodiscard]] BrowserResult open_in_chromium(const std::string& url, const std::string& init_script,
                                             const std::string& probe_expression, const BrowserOptions& options);

/// Standard base64 decoding (for screenshots); throws std::invalid_argument on bad input.
[[nodiscard]] std::string base64_decode(const std::string& text);

}  // namespace upanel::testing
