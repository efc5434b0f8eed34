// ReportView + templates -> HTML. html.cpp is the only file that includes the Mustache engine (R4).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "report/view.hpp"

namespace upanel::report {

/// The templates and the scripts the page inlines.
struct Assets {
  std::string main_template;                    ///< report.mustache
  std::map<std::string, std::string> partials;  ///< other *.mustache files by stem ("table", "plot", ...)
  std::string css;                              ///< report.css
  std::string report_js;                        ///< report.js: plot set-up, CSV downloads, print
  std::string viewer_js;                        ///< viewer.js: the 3-D view
  std::string dygraphs_js;                      ///< libjs-dygraphs dygraph.min.js ("" when missing)
  std::string dygraphs_css;                     ///< libjs-dygraphs dygraph.min.css
  std::string synchronizer_js;                  ///< libjs-dygraphs extras/synchronizer.js
  std::string three_js;                         ///< libjs-three three.min.js ("" when missing)
  std::string orbit_controls_js;                ///< libjs-three examples/js/controls/OrbitControls.js
};

/// Reads report.mustache, every other *.mustache as a partial (names hold a hyphen), report.css, report.js and
/// viewer.js from `templates_dir`, and the Debian JavaScript libraries under `javascript_dir`.
/// Checks that the templates parse and that every partial they name exists. Throws
/// TemplateError for template problems; a missing library is a warning (appended to
/// `warnings`, naming the package) and the page explains what is missing.
[[nodiscard]] Assets load_assets(const std::string& templates_dir, const std::string& javascript_dir, bool need_three,
                                 std::vector<std::string>& warnings);

/// The page's Content-Security-Policy: only `scripts` (the exact texts inlined, allowed by
/// their SHA-256) run, no inline event handler, no network; styles and data: URIs for images
/// and videos are allowed. Empty scripts are left out.
[[nodiscard]] std::string content_security_policy(const std::vector<std::string>& scripts);

/// Renders the page. Throws TemplateError when rendering fails.
[[nodiscard]] std::string render_html(const ReportView& view, const Assets& assets);

}  // namespace upanel::report
