// The report pipeline: read run directories, build the view, render the templates, write.
#include "report/report.hpp"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <stdexcept>

#include "common/text.hpp"
#include "report/build_view.hpp"
#include "report/errors.hpp"
#include "report/html.hpp"
#include "report/run_data.hpp"
#include "solver/snapshot/run_dir.hpp"

#ifndef UPANEL_TEMPLATES_DIR
#error "UPANEL_TEMPLATES_DIR must be defined (report/CMakeLists.txt)"
#endif

namespace upanel::report {
namespace fs = std::filesystem;

namespace {}  // namespace

std::string default_templates_dir() { return UPANEL_TEMPLATES_DIR; }

std::string default_report_path(const std::vector<std::string>& run_dirs) {
  if (run_dirs.size() == 1) return (fs::path(run_dirs[0]) / "report.html").string();
  return "comparison.html";
}

RenderedReport render_report(const std::vector<std::string>& run_dirs, const std::string& out_file,
                             const ReportOptions& options) {
  if (run_dirs.empty()) throw std::invalid_argument("report: no run directory given");
  std::vector<RunData> runs;
  runs.reserve(run_dirs.size());
  for (const std::string& d : run_dirs) runs.push_back(read_run_data(d));
  assign_labels(runs);

  RenderedReport out;
  out.comparison = runs.size() > 1;
  BuildOptions b;
  const std::string file = out_file.empty() ? default_report_path(run_dirs) : out_file;
  b.out_directory = fs::absolute(file).parent_path().lexically_normal().string();
  b.generator = options.generator;
  b.generated_utc = options.generated_utc.empty() ? utc_now() : options.generated_utc;
  b.max_inline_video_bytes = options.max_inline_video_bytes;
  b.strip_frames = options.strip_frames;
  b.three_d_view = options.three_d_view;
  b.view3d = options.view3d;
  b.sweep_table = options.sweep_table;
  const ReportView view = build_view(runs, b, out.warnings);
  const Assets assets = load_assets(options.templates_dir.empty() ? default_templates_dir() : options.templates_dir,
                                    options.javascript_dir, view.view3d.has_value(), out.warnings);
  out.html = render_html(view, assets);
  return out;
}

ReportResult write_report(const std::vector<std::string>& run_dirs, const std::string& out_file,
                          const ReportOptions& options) {
  const std::string file = out_file.empty() ? default_report_path(run_dirs) : out_file;
  RenderedReport r = render_report(run_dirs, file, options);
  ReportResult result;
  result.file = fs::absolute(file).lexically_normal().string();
  const fs::path parent = fs::path(result.file).parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw ReportIoError(parent.string() + ": cannot create the directory: " + ec.message());
  snapshot::write_file_atomic(result.file, r.html);
  result.bytes = r.html.size();
  result.warnings = std::move(r.warnings);
  result.comparison = r.comparison;
  if (run_dirs.size() == 1) {
    // Listed in the manifest only when it lives inside the run directory (R3: paths there
    // are relative to the directory).
    const fs::path dir = fs::absolute(run_dirs[0]).lexically_normal();
    const fs::path rel = fs::path(result.file).lexically_relative(dir);
    if (!rel.empty() && *rel.begin() != "..") {
      snapshot::record_products(dir.string(), {{"report", rel.string()}});
      result.recorded = true;
    }
  }
  return result;
}

}  // namespace upanel::report
