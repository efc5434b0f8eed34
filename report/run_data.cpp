// Reading a run directory's optional tables and products: sections.csv, probes.csv, flight.csv,
// validation.json, frames and animation (found through manifest "files", architecture R3).
#include "report/run_data.hpp"

#include "report/encode.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "report/errors.hpp"

namespace upanel::report {
namespace fs = std::filesystem;

namespace {

std::map<std::string, std::string> products_of(const snapshot::RunDirectory& run) {
  std::map<std::string, std::string> files;
  for (const auto& [key, value] : run.info.products) files[key] = value;
  return files;
}

/// Step number of "step_NNNNNN.png" / "step_NNNNNN.vtp", -1 for other names.
int step_of(const std::string& file_name) {
  if (file_name.rfind("step_", 0) != 0) return -1;
  const std::size_t dot = file_name.find('.');
  int step = -1;
  const char* first = file_name.data() + 5;
  const char* last = file_name.data() + (dot == std::string::npos ? file_name.size() : dot);
  const std::from_chars_result r = std::from_chars(first, last, step);
  return r.ec == std::errc() && r.ptr == last ? step : -1;
}

}  // namespace

RunData read_run_data(const std::string& directory) {
  RunData d;
  d.directory = fs::absolute(directory).lexically_normal().string();
  while (d.directory.size() > 1 && d.directory.back() == '/') d.directory.pop_back();
  d.run = snapshot::read_run_directory(d.directory);
  const fs::path dir(d.directory);
  const std::map<std::string, std::string> files = products_of(d.run);
  const auto product = [&](const std::string& key, const std::string& fallback) -> std::string {
    const auto it = files.find(key);
    if (it != files.end()) return (dir / it->second).lexically_normal().string();
    if (fallback.empty()) return "";
    const fs::path p = dir / fallback;
    return fs::exists(p) && snapshot::outside_run_directory(d.directory, fallback).empty() ? p.string() : "";
  };

  if (const std::string sections = product("sections", ""); !sections.empty() && fs::exists(sections))
    d.sections = snapshot::read_sections(sections);
  if (const std::string chordwise = product("chordwise", ""); !chordwise.empty() && fs::exists(chordwise))
    d.chordwise = snapshot::read_chordwise(chordwise);
  if (const std::string cuts = product("cuts", ""); !cuts.empty() && fs::exists(cuts))
    d.cuts = snapshot::read_cuts(cuts);
  if (const std::string flight = product("flight", ""); !flight.empty() && fs::exists(flight))
    d.flight = snapshot::read_flight(flight);
  if (const std::string steps = product("steps", ""); !steps.empty() && fs::exists(steps))
    d.steps = snapshot::read_steps(steps);
  if (const std::string probes = product("probes", ""); !probes.empty() && fs::exists(probes)) {
    d.probes = snapshot::read_probes(probes);
  }
  // validation.json is written by the app for cases that declare references; it may or may
  // not be listed in "files".
  if (const std::string validation = product("validation", "validation.json"); !validation.empty())
    d.validation = snapshot::read_validation(validation, d.directory);

  // Step -> time from the snapshot list (frames are named after the snapshot's step).
  std::map<int, double> step_time;
  for (const auto& [time, file] : d.run.snapshots) step_time[step_of(fs::path(file).filename().string())] = time;
  for (const auto& [time, file] : d.run.snapshots) d.snapshots.push_back((dir / file).lexically_normal().string());
  if (!d.snapshots.empty()) d.last_snapshot = d.snapshots.back();

  // Views: files.frames (the single-view layout) and files."frames.NAME", in manifest order;
  // an empty path is a product a later render replaced.
  const auto read_frames = [&](const std::string& frames) {
    std::vector<Frame> out;
    std::vector<std::string> names;
    for (const fs::directory_entry& e : fs::directory_iterator(frames))
      // The frames folder itself is checked (product()): only a symlink in it can lead out.
      if (e.is_regular_file() && e.path().extension() == ".png" &&
          (!e.is_symlink() ||
           snapshot::outside_run_directory(d.directory, fs::relative(e.path(), dir).string()).empty()))
        names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    for (const std::string& n : names) {
      Frame f;
      f.path = (fs::path(frames) / n).string();
      f.step = step_of(n);
      const auto it = step_time.find(f.step);
      f.time = it == step_time.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
      out.push_back(std::move(f));
    }
    return out;
  };
  for (const auto& [key, value] : d.run.info.products) {
    if (value.empty() || (key != "frames" && key.rfind("frames.", 0) != 0)) continue;
    const std::string frames = product(key, "");
    if (frames.empty() || !fs::is_directory(frames)) continue;
    RenderedView v;
    v.name = key == "frames" ? "" : key.substr(7);
    v.frames = read_frames(frames);
    if (v.frames.empty() && !v.name.empty()) continue;
    const std::string animation_key = v.name.empty() ? "animation" : "animation." + v.name;
    if (files.count(animation_key) && !files.at(animation_key).empty())
      if (const std::string video = product(animation_key, ""); fs::is_regular_file(video)) {
        v.video = video;
        v.video_bytes = fs::file_size(video);
      }
    d.views.push_back(std::move(v));
  }
  if (!d.views.empty()) {
    d.frames = d.views.front().frames;
    d.video = d.views.front().video;
    d.video_bytes = d.views.front().video_bytes;
  }
  return d;
}

}  // namespace upanel::report
