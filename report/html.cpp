// ReportView -> Mustache data -> HTML; the only translation unit that includes the template
// engine (kainjow mustache, Debian libkainjow-mustache-dev), architecture R4.
#include "report/html.hpp"

#include <kainjow/mustache.hpp>

#include <nettle/sha2.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <utility>

#include "common/base64.hpp"
#include "report/encode.hpp"
#include "report/errors.hpp"

namespace upanel::report {
namespace fs = std::filesystem;
namespace mus = kainjow::mustache;

namespace {

std::string read_template(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TemplateError(path.string() + ": cannot read the template");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Removes "//# sourceMappingURL=..." lines and "/*# sourceMappingURL=... */" comments: they
/// name files that are not next to the report (browsers fetch them only with developer tools
/// open, but a self-contained page names none).
std::string strip_source_maps(std::string text) {
  for (const auto& [marker, end_marker] : {std::pair<std::string, std::string>{"//# sourceMappingURL=", "\n"},
                                           std::pair<std::string, std::string>{"/*# sourceMappingURL=", "*/"}}) {
    for (std::size_t at = text.find(marker); at != std::string::npos; at = text.find(marker, at)) {
      std::size_t end = text.find(end_marker, at);
      end = end == std::string::npos ? text.size() : (end_marker == "*/" ? end + 2 : end);
      text.erase(at, end - at);
    }
  }
  return text;
}

/// Reads an optional library file; "" and a warning naming the Debian package when missing.
std::string read_library(const fs::path& path, const std::string& package, const std::string& what,
                         std::vector<std::string>& warnings) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    warnings.push_back(path.string() + " not found: " + what + " (install the Debian package " + package + ")");
    return "";
  }
  std::ostringstream s;
  s << in.rdbuf();
  return checked_inline_script(strip_source_maps(s.str()), path.string());
}

/// Every "{{> name}}" a template uses.
std::set<std::string> partials_used(const std::string& text) {
  static const std::regex kPartial(R"(\{\{\s*>\s*([A-Za-z0-9_.-]+)\s*\}\})");
  std::set<std::string> names;
  for (std::sregex_iterator it(text.begin(), text.end(), kPartial), end; it != end; ++it) names.insert((*it)[1].str());
  return names;
}

void check_parses(const std::string& text, const std::string& file) {
  const mus::mustache t{text};
  if (!t.is_valid()) throw TemplateError(file + ": " + t.error_message());
}

/// A string and its "has_" companion: Mustache renders a section for any string, even an
/// empty one, so conditionals test the boolean.
void put(mus::data& d, const std::string& key, const std::string& value) {
  d.set(key, value);
  d.set("has_" + key, !value.empty());
}

mus::data cell_data(const Cell& c) {
  mus::data d;
  put(d, "text", c.text);
  d.set("numeric", c.numeric);
  put(d, "css", c.css);
  put(d, "bar", c.bar);
  put(d, "title", c.title);
  put(d, "swatch", c.swatch);
  return d;
}

mus::data table_data(const Table& t) {
  mus::data d;
  put(d, "caption", t.caption);
  put(d, "note", t.note);
  put(d, "download_id", t.download_id);
  put(d, "download_file", t.download_file);
  mus::data header{mus::data::type::list};
  for (const Cell& c : t.header) header.push_back(cell_data(c));
  d.set("header", header);
  mus::data rows{mus::data::type::list};
  for (const std::vector<Cell>& row : t.rows) {
    mus::data r;
    mus::data cells{mus::data::type::list};
    for (const Cell& c : row) cells.push_back(cell_data(c));
    r.set("cells", cells);
    rows.push_back(r);
  }
  d.set("rows", rows);
  d.set("has_rows", !t.rows.empty());
  return d;
}

mus::data plot_data(const Plot& p) {
  mus::data d;
  put(d, "id", p.id);
  put(d, "title", p.title);
  put(d, "note", p.note);
  put(d, "file", p.file);
  d.set("wide", p.wide);
  put(d, "start_toggle", p.start_toggle);
  put(d, "start_title", p.start_title);
  return d;
}

/// A Mustache list of `to_data(item)` for every item.
template <typename T, typename F>
mus::data list_of(const std::vector<T>& items, F to_data) {
  mus::data list{mus::data::type::list};
  for (const T& item : items) list.push_back(to_data(item));
  return list;
}

mus::data plots_data(const std::vector<Plot>& plots) { return list_of(plots, plot_data); }

mus::data image_data(const Image& i) {
  mus::data d;
  put(d, "src", i.src);
  put(d, "alt", i.alt);
  put(d, "caption", i.caption);
  return d;
}

mus::data images_data(const std::vector<Image>& images) { return list_of(images, image_data); }

mus::data animation_view_data(const AnimationView& a) {
  mus::data d;
  put(d, "view_heading", a.heading);
  put(d, "view_anchor", a.anchor);
  d.set("needs_video", a.needs_video);
  d.set("has_video", a.video.has_value());
  if (a.video) {
    mus::data v;
    put(v, "src", a.video->src);
    put(v, "type", a.video->type);
    put(v, "caption", a.video->caption);
    put(v, "link", a.video->link);
    v.set("embedded", a.video->embedded);
    v.set("playable", a.video->playable);
    d.set("video", v);
  }
  d.set("strip", images_data(a.strip));
  d.set("has_strip", !a.strip.empty());
  put(d, "strip_note", a.strip_note);
  return d;
}

mus::data run_data(const RunSection& r) {
  mus::data d;
  put(d, "anchor", r.anchor);
  put(d, "heading", r.heading);
  d.set("images", images_data(r.images));
  d.set("has_images", !r.images.empty());
  d.set("two_images", r.images.size() > 1);
  d.set("needs_frames", r.needs_frames);
  put(d, "render_command", r.render_command);
  put(d, "report_command", r.report_command);
  mus::data views{mus::data::type::list};
  for (const AnimationView& a : r.views) views.push_back(animation_view_data(a));
  d.set("views", views);
  d.set("has_animation", !r.views.empty());
  put(d, "case_file", r.case_file);
  put(d, "yaml", r.yaml);
  return d;
}

mus::data view_data(const ReportView& v, const Assets& a) {
  mus::data d;
  put(d, "title", v.title);
  put(d, "description", v.description);
  put(d, "generator", v.generator);
  put(d, "generated", v.generated);
  d.set("comparison", v.comparison);
  d.set("single", !v.comparison);
  put(d, "status_text", v.status_text);
  put(d, "status_css", v.status_css);
  put(d, "status_message", v.status_message);
  mus::data facts{mus::data::type::list};
  for (const Fact& f : v.facts) {
    mus::data x;
    put(x, "label", f.label);
    put(x, "value", f.value);
    put(x, "css", f.css);
    facts.push_back(x);
  }
  d.set("facts", facts);
  d.set("runs_overview", table_data(v.runs_overview));
  d.set("has_runs_overview", !v.runs_overview.empty());
  mus::data notes{mus::data::type::list};
  for (const std::string& n : v.notes) {
    mus::data x;
    put(x, "text", n);
    notes.push_back(x);
  }
  d.set("notes", notes);
  d.set("has_notes", !v.notes.empty());

  d.set("key_results", table_data(v.key_results));
  d.set("has_key_results", !v.key_results.empty());
  d.set("geometry", table_data(v.geometry));
  d.set("has_geometry", !v.geometry.empty());

  d.set("steady", v.steady);
  d.set("loads_table", table_data(v.loads_table));
  d.set("has_loads_table", !v.loads_table.empty());
  mus::data groups{mus::data::type::list};
  for (const PlotGroup& g : v.load_groups) {
    mus::data x;
    put(x, "anchor", g.anchor);
    put(x, "title", g.title);
    put(x, "note", g.note);
    x.set("plots", plots_data(g.plots));
    x.set("minor_plots", plots_data(g.minor_plots));
    x.set("has_minor_plots", !g.minor_plots.empty());
    groups.push_back(x);
  }
  d.set("load_groups", groups);
  d.set("has_load_groups", !v.load_groups.empty());
  d.set("many_load_groups", v.load_groups.size() > 1);
  put(d, "loads_note", v.loads_note);
  d.set("has_loads", !v.loads_table.empty() || !v.load_groups.empty() || !v.loads_note.empty());

  d.set("flight_tables", list_of(v.flight_tables, table_data));
  d.set("flight_plots", plots_data(v.flight_plots));
  d.set("has_flight", !v.flight_plots.empty() || !v.flight_tables.empty());
  put(d, "flight_note", v.flight_note);
  put(d, "flight_constant_note", v.flight_constant_note);

  d.set("section_plots", plots_data(v.section_plots));
  d.set("has_sections", !v.section_plots.empty() || !v.chordwise_plots.empty());
  put(d, "sections_note", v.sections_note);
  d.set("chordwise_plots", plots_data(v.chordwise_plots));
  d.set("has_chordwise", !v.chordwise_plots.empty());
  put(d, "chordwise_note", v.chordwise_note);
  d.set("cut_plots", plots_data(v.cut_plots));
  d.set("has_cuts", !v.cut_plots.empty());
  put(d, "cuts_note", v.cuts_note);
  d.set("probe_plots", plots_data(v.probe_plots));
  d.set("has_probe_plots", !v.probe_plots.empty());
  d.set("probe_table", table_data(v.probe_table));
  d.set("has_probe_table", !v.probe_table.empty());
  d.set("has_probes", !v.probe_plots.empty() || !v.probe_table.empty());
  d.set("harmonics_table", table_data(v.harmonics_table));
  put(d, "harmonics_note", v.harmonics_note);
  d.set("sweep_table", table_data(v.sweep_table));
  d.set("sweep_plots", plots_data(v.sweep_plots));
  put(d, "sweep_note", v.sweep_note);
  put(d, "frames_hint", v.frames_hint);
  d.set("has_sweep", !v.sweep_table.empty());

  d.set("has_validation", v.has_validation);
  put(d, "validation_summary", v.validation_summary);
  put(d, "validation_css", v.validation_css);
  d.set("validation_table", table_data(v.validation_table));
  d.set("has_validation_table", !v.validation_table.empty());
  d.set("validation_plots", plots_data(v.validation_plots));
  d.set("has_validation_plots", !v.validation_plots.empty());
  put(d, "validation_note", v.validation_note);

  mus::data runs{mus::data::type::list};
  bool any_animation = false;
  for (const RunSection& r : v.runs) {
    runs.push_back(run_data(r));
    any_animation = any_animation || !r.views.empty();
  }
  d.set("runs", runs);
  d.set("any_animation", any_animation);

  d.set("has_view3d", v.view3d.has_value() && !a.three_js.empty());
  if (v.view3d) {
    mus::data x;
    put(x, "caption", v.view3d->caption);
    put(x, "field_label", v.view3d->field_label);
    put(x, "gradient", v.view3d->gradient);
    put(x, "clip_note", v.view3d->clip_note);
    put(x, "data_json", v.view3d->data_json);
    x.set("has_steps", v.view3d->snapshots > 1);
    x.set("last_index", std::to_string(std::max(0, v.view3d->snapshots - 1)));
    put(x, "step_label", v.view3d->step_label);
    put(x, "steps_note", v.view3d->steps_note);
    mus::data ticks{mus::data::type::list};
    for (const Tick& t : v.view3d->ticks) {
      mus::data y;
      put(y, "label", t.label);
      put(y, "position", t.position);
      ticks.push_back(y);
    }
    x.set("ticks", ticks);
    d.set("view3d", x);
  }

  d.set("diagnostics", table_data(v.diagnostics));
  d.set("phases", table_data(v.phases));
  d.set("has_phases", !v.phases.empty());
  d.set("cost_plots", plots_data(v.cost_plots));
  d.set("has_cost_plots", !v.cost_plots.empty());

  mus::data toc{mus::data::type::list};
  for (const TocEntry& t : v.toc) {
    if (t.anchor == "view3d" && a.three_js.empty()) continue;  // no three.js, no 3-D view
    mus::data x;
    put(x, "anchor", t.anchor);
    put(x, "title", t.title);
    toc.push_back(x);
  }
  d.set("toc", toc);
  put(d, "data_json", v.data_json);

  put(d, "inline_css", a.css);
  put(d, "inline_dygraphs_css", a.dygraphs_css);
  put(d, "inline_dygraphs_js", a.dygraphs_js);
  put(d, "inline_synchronizer_js", a.synchronizer_js);
  put(d, "inline_report_js", a.report_js);
  put(d, "inline_three_js", a.three_js);
  put(d, "inline_orbit_controls_js", a.orbit_controls_js);
  put(d, "inline_viewer_js", a.viewer_js);
  put(d, "content_security_policy",
      content_security_policy(
          {a.dygraphs_js, a.synchronizer_js, a.report_js, a.three_js, a.orbit_controls_js, a.viewer_js}));
  for (const auto& [name, text] : a.partials) d.set(name, mus::partial([t = text]() { return t; }));
  return d;
}

}  // namespace

std::string content_security_policy(const std::vector<std::string>& scripts) {
  // A report is a page people mail on: whatever a string in it holds, only upanel's own
  // scripts run (each allowed by its hash, so inline event handlers and injected <script>s do
  // not), and nothing is fetched from the network.
  std::string sources;
  for (const std::string& script : scripts) {
    if (script.empty()) continue;
    sha256_ctx ctx;
    sha256_init(&ctx);
    sha256_update(&ctx, script.size(), reinterpret_cast<const std::uint8_t*>(script.data()));
    std::string digest(SHA256_DIGEST_SIZE, '\0');
    sha256_digest(&ctx, SHA256_DIGEST_SIZE, reinterpret_cast<std::uint8_t*>(digest.data()));
    sources += " 'sha256-" + base64(digest) + "'";
  }
  return "default-src 'none'; script-src" + (sources.empty() ? std::string(" 'none'") : sources) +
         "; style-src 'unsafe-inline'; img-src data: blob:; media-src 'self' data: blob:; font-src data:; "
         "base-uri 'none'; form-action 'none'";
}

Assets load_assets(const std::string& templates_dir, const std::string& javascript_dir, bool need_three,
                   std::vector<std::string>& warnings) {
  const fs::path dir(templates_dir);
  if (!fs::is_directory(dir)) throw TemplateError(templates_dir + ": not a template directory");
  Assets a;
  a.main_template = read_template(dir / "report.mustache");
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".mustache" || e.path().filename() == "report.mustache") continue;
    const std::string name = e.path().stem().string();
    // Partials share the lookup namespace of the page's data (kainjow); data keys use
    // underscores, so a hyphen keeps the two apart.
    if (name.find('-') == std::string::npos)
      throw TemplateError(e.path().string() +
                          ": a partial's name must contain a hyphen (e.g. \"data-table\"), so it "
                          "cannot be mistaken for a data key");
    a.partials[name] = read_template(e.path());
  }
  check_parses(a.main_template, (dir / "report.mustache").string());
  std::set<std::string> used = partials_used(a.main_template);
  for (const auto& [name, text] : a.partials) {
    check_parses(text, (dir / (name + ".mustache")).string());
    for (const std::string& u : partials_used(text)) used.insert(u);
  }
  for (const std::string& u : used)
    if (a.partials.count(u) == 0)
      throw TemplateError((dir / (u + ".mustache")).string() + ": partial {{> " + u + "}} is used but does not exist");
  // A partial that includes itself, directly or through others, expands for ever (kainjow
  // recurses until the stack overflows): refused, naming the cycle. The report's data is not
  // recursive, so no template needs one.
  std::map<std::string, std::set<std::string>> includes;
  for (const auto& [name, text] : a.partials) includes[name] = partials_used(text);
  std::map<std::string, int> state;  // 0 unvisited, 1 on the current path, 2 done
  std::vector<std::string> path;
  std::function<void(const std::string&)> visit = [&](const std::string& name) {
    state[name] = 1;
    path.push_back(name);
    for (const std::string& next : includes[name]) {
      if (state[next] == 1) {
        std::string cycle;
        for (auto it = std::find(path.begin(), path.end(), next); it != path.end(); ++it) cycle += *it + " -> ";
        throw TemplateError((dir / (name + ".mustache")).string() + ": partial {{> " + next + "}} includes itself (" +
                            cycle + next + "); a partial may not include itself");
      }
      if (state[next] == 0) visit(next);
    }
    path.pop_back();
    state[name] = 2;
  };
  for (const auto& [name, text] : a.partials)
    if (state[name] == 0) visit(name);
  a.css = read_template(dir / "report.css");
  try {
    a.report_js = checked_inline_script(read_template(dir / "report.js"), (dir / "report.js").string());
    a.viewer_js = checked_inline_script(read_template(dir / "viewer.js"), (dir / "viewer.js").string());
  } catch (const ReportIoError& e) {
    throw TemplateError(e.what());
  }
  const fs::path js(javascript_dir);
  a.dygraphs_js = read_library(js / "dygraphs" / "dygraph.min.js", "libjs-dygraphs",
                               "plots are replaced by their CSV data", warnings);
  if (!a.dygraphs_js.empty()) {
    std::vector<std::string> ignored;
    a.dygraphs_css = read_library(js / "dygraphs" / "dygraph.min.css", "libjs-dygraphs", "", ignored);
    a.synchronizer_js = read_library(js / "dygraphs" / "extras" / "synchronizer.js", "libjs-dygraphs",
                                     "plots zoom one by one", warnings);
  }
  if (need_three) {
    a.three_js = read_library(js / "three" / "three.min.js", "libjs-three", "no 3-D view", warnings);
    if (!a.three_js.empty())
      a.orbit_controls_js = read_library(js / "three" / "examples" / "js" / "controls" / "OrbitControls.js",
                                         "libjs-three", "no 3-D view", warnings);
    if (a.orbit_controls_js.empty()) a.three_js.clear();
  }
  return a;
}

std::string render_html(const ReportView& view, const Assets& assets) {
  mus::mustache page{assets.main_template};
  if (!page.is_valid()) throw TemplateError("report.mustache: " + page.error_message());
  const mus::data data = view_data(view, assets);
  std::string html = page.render(data);
  if (!page.is_valid()) throw TemplateError("rendering report.mustache: " + page.error_message());
  return html;
}

}  // namespace upanel::report
