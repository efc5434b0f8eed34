// Golden text of generated reports: synthetic run directories -> HTML, normalised (paths,
// inlined libraries and styles, base64 payloads; the page's plot data pretty-printed with each
// CSV on its own lines) and compared with tests/data/report/*.html.golden. A missing baseline
// fails; UPANEL_UPDATE_GOLDEN=1 rewrites the baselines on purpose.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "report/report.hpp"

namespace upanel {
namespace {
namespace fs = std::filesystem;

const std::string kData = UPANEL_REPORT_TEST_DATA;
const std::string kOut = UPANEL_REPORT_TEST_OUTPUT;
/// Fixed "report generated" time, so the page does not change from run to run.
constexpr const char* kGenerated = "2026-02-03T04:05:06Z";

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void replace_all(std::string& text, const std::string& from, const std::string& to) {
  if (from.empty()) return;
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
}

/// The page's data JSON as lines: one header line per plot or download, then its CSV.
std::string readable_data(const std::string& json_text) {
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(json_text);
  std::string out = "\n";
  for (const char* section : {"plots", "downloads"}) {
    for (const auto& [id, spec] : j[section].items()) {
      nlohmann::ordered_json options = spec;
      options.erase("csv");
      out += "[" + std::string(section) + " " + id + "] " + options.dump() + "\n";
      out += spec["csv"].get<std::string>();
    }
  }
  return out;
}

/// Replaces the content of every element that starts with `open_prefix` (up to its '>') and
/// ends with `close` by "[inlined]". (std::regex recurses per character and overflows the stack
/// on the megabyte-long inlined libraries, hence the plain search.)
void blank_elements(std::string& html, const std::string& open_prefix, const std::string& close) {
  for (std::size_t at = html.find(open_prefix); at != std::string::npos; at = html.find(open_prefix, at + 1)) {
    const std::size_t body = html.find('>', at) + 1;
    const std::size_t end = html.find(close, body);
    if (end == std::string::npos) return;
    html.replace(body, end - body, "[inlined]");
  }
}

bool is_base64(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '/' || c == '='; }

/// Paths, inlined assets and binary payloads out; everything the report code decides stays in.
std::string normalise(std::string html, const std::string& runs_root) {
  replace_all(html, runs_root, "<RUNS>");
  blank_elements(html, "<style", "</style>");
  blank_elements(html, "<script data-inline=", "</script>");
  // Data URIs keep their type and size.
  const std::string marker = ";base64,";
  for (std::size_t at = html.find(marker); at != std::string::npos; at = html.find(marker, at + 1)) {
    std::size_t end = at + marker.size();
    while (end < html.size() && is_base64(html[end])) ++end;
    const std::size_t n = end - at - marker.size();
    html.replace(at + marker.size(), n, "[" + std::to_string(n) + " chars]");
  }
  // Base64 arrays of the 3-D view: JSON strings of 64 or more base64 characters.
  std::string out;
  std::size_t i = 0;
  while (i < html.size()) {
    if (html[i] == '"') {
      std::size_t end = i + 1;
      while (end < html.size() && is_base64(html[end])) ++end;
      if (end < html.size() && html[end] == '"' && end - i - 1 >= 64) {
        out += "\"[base64]\"";
        i = end + 1;
        continue;
      }
    }
    out += html[i++];
  }
  html = std::move(out);
  const std::string open = "<script type=\"application/json\" id=\"upanel-data\">";
  const std::size_t a = html.find(open);
  if (a != std::string::npos) {
    const std::size_t b = html.find("</script>", a);
    const std::string json = html.substr(a + open.size(), b - a - open.size());
    html.replace(a + open.size(), json.size(), readable_data(json));
  }
  return html;
}

void expect_matches_golden(const std::string& html, const std::string& name) {
  const std::string baseline = kData + "/" + name + ".html.golden";
  const char* update = std::getenv("UPANEL_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    std::ofstream(baseline, std::ios::binary) << html;
    std::printf("updated %s\n", baseline.c_str());
    return;
  }
  ASSERT_TRUE(fs::exists(baseline)) << "missing baseline " << baseline
                                    << "; create it on purpose with UPANEL_UPDATE_GOLDEN=1 and review it";
  const std::string expected = read_text(baseline);
  if (expected == html) return;
  const std::string actual_path = kOut + "/" + name + ".actual.html";
  std::ofstream(actual_path, std::ios::binary) << html;
  std::istringstream e(expected), a(html);
  std::string el, al;
  int line = 0;
  while (true) {
    ++line;
    const bool more_e = static_cast<bool>(std::getline(e, el));
    const bool more_a = static_cast<bool>(std::getline(a, al));
    if (!more_e && !more_a) break;
    if (el != al || more_e != more_a) {
      ADD_FAILURE() << name << ": differs from " << baseline << " at line " << line
                    << "\n  expected: " << el.substr(0, 300) << "\n  actual:   " << al.substr(0, 300)
                    << "\nwhole output: " << actual_path << "\n(diff -u " << baseline << " " << actual_path
                    << "; if the change is intended, rerun with UPANEL_UPDATE_GOLDEN=1)";
      return;
    }
  }
  ADD_FAILURE() << name << ": differs from " << baseline << " (line endings?); output " << actual_path;
}

/// Run directories of one test (ctest runs each test in its own process, maybe in parallel).
class ReportGolden : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = kOut + "/golden_runs/" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(root_);
  }
  static testing::SyntheticRunOptions flyby() {
    testing::SyntheticRunOptions o;
    o.steps = 12;
    o.snapshot_every = 4;
    return o;
  }
  static report::ReportOptions options() {
    report::ReportOptions o;
    o.generator = "upanel golden-test";
    o.generated_utc = kGenerated;
    return o;
  }
  std::string render(const std::vector<std::string>& dirs, const std::string& out) const {
    const report::RenderedReport r = report::render_report(dirs, out, options());
    EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
    return normalise(r.html, root_);
  }
  std::string root_;
};

TEST_F(ReportGolden, UnsteadyTwoBodyRun) {
  testing::write_unsteady_fixture(root_ + "/flyby", flyby());
  expect_matches_golden(render({root_ + "/flyby"}, root_ + "/flyby/report.html"), "unsteady");
}

TEST_F(ReportGolden, SteadyRunHasTablesNotTimeHistories) {
  testing::write_steady_fixture(root_ + "/steady");
  expect_matches_golden(render({root_ + "/steady"}, root_ + "/steady/report.html"), "steady");
}

TEST_F(ReportGolden, ComparisonOfTwoRuns) {
  testing::write_unsteady_fixture(root_ + "/flyby", flyby());
  testing::SyntheticRunOptions fine = flyby();
  fine.name = "flyby_fine";
  fine.steps = 24;
  fine.dt = 0.05;
  fine.lift_scale = 1.1;
  fine.frames = false;
  fine.snapshot_every = 8;
  testing::write_unsteady_fixture(root_ + "/flyby_fine", fine);
  expect_matches_golden(render({root_ + "/flyby", root_ + "/flyby_fine"}, root_ + "/comparison.html"), "comparison");
}

TEST_F(ReportGolden, FailedRunSaysWhatHappened) {
  testing::SyntheticRunOptions cut;
  cut.name = "flyby_cut";
  cut.steps = 6;
  cut.frames = false;
  cut.validation = false;
  cut.sections = false;
  cut.status = snapshot::RunStatus::NumericalFailure;
  cut.message = "step 7: non-finite doublet strengths on body aircraft (wake blow-up)";
  testing::write_unsteady_fixture(root_ + "/flyby_cut", cut);
  expect_matches_golden(render({root_ + "/flyby_cut"}, root_ + "/flyby_cut/report.html"), "failed_run");
}

}  // namespace
}  // namespace upanel
