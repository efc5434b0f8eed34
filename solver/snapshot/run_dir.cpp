// Run directory files: atomic writes, loads.csv, manifest.json, and the writer/reader pair.
#include "solver/snapshot/run_dir.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "common/csv.hpp"
#include "common/errors.hpp"
#include "common/file_io.hpp"
#include "common/text.hpp"
#include "solver/snapshot/vtp.hpp"

namespace upanel::snapshot {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;  // keeps keys in the order written (bodies' pairs, products)

namespace {

/// outside_run_directory for a run directory already resolved to `root` (weakly_canonical).
std::string outside_root(const fs::path& root, const std::string& relative) {
  const fs::path rel = fs::path(relative).lexically_normal();
  if (rel.is_absolute() || (!rel.empty() && *rel.begin() == ".."))
    return "'" + relative + "' leads outside the run directory; expected a path inside it";
  std::error_code ec;
  const fs::path target = fs::weakly_canonical(root / rel, ec);
  if (ec) return "";
  const auto mismatch = std::mismatch(root.begin(), root.end(), target.begin(), target.end());
  if (mismatch.first != root.end())
    return "'" + relative + "' is a symbolic link to " + target.string() +
           ", outside the run directory; expected a file inside it (upanel embeds no file from elsewhere)";
  return "";
}

std::string os_reason(int error) { return std::error_code(error, std::generic_category()).message(); }

std::string tmp_path_for(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  const fs::path p(path);
  const std::string name =
      "." + p.filename().string() + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
  return (p.parent_path() / name).string();
}

/// ".NAME.tmp.PID.N": a temporary of write_file_atomic that a killed process left behind.
bool is_stale_temporary(const std::string& name) {
  if (name.size() < 2 || name[0] != '.') return false;
  const std::size_t tmp = name.rfind(".tmp.");
  if (tmp == std::string::npos || tmp == 0) return false;
  const std::string_view rest = std::string_view(name).substr(tmp + 5);
  const std::size_t dot = rest.find('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 == rest.size()) return false;
  const auto digits = [](std::string_view s) {
    return !s.empty() && s.find_first_not_of("0123456789") == std::string_view::npos;
  };
  return digits(rest.substr(0, dot)) && digits(rest.substr(dot + 1));
}

bool is_step_file(const std::string& name) {
  constexpr std::string_view prefix = "step_";
  constexpr std::string_view suffix = ".vtp";
  if (name.size() <= prefix.size() + suffix.size()) return false;
  if (name.compare(0, prefix.size(), prefix) != 0) return false;
  if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return false;
  const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  return digits.find_first_not_of("0123456789") == std::string::npos;
}

void write_all(int fd, const char* data, std::size_t size, const std::string& path, const char* verb) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(std::string("cannot ") + verb + " " + path + ": " + os_reason(errno));
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

/// Appends `content` with one write(2) (looping only on a short write) to an existing file.
/// On failure the file is truncated back to its old size, so no partial line stays behind.
void append_to_file(const std::string& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) throw IoError("cannot append to " + path + ": " + os_reason(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    throw IoError("cannot append to " + path + ": " + os_reason(err));
  }
  try {
    write_all(fd, content.data(), content.size(), path, "append to");
  } catch (...) {
    if (::ftruncate(fd, st.st_size) != 0) { /* the IoError below already says the file is bad */
    }
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) throw IoError("cannot append to " + path + ": " + os_reason(errno));
}

// ---------------------------------------------------------------------------------------
// loads.csv

void append_number(std::string& out, double value) { out += format_exact(value); }

std::string csv_header(const std::vector<std::string>& names) {
  std::string out = "time";
  for (const std::string& name : names) {
    out += ',';
    out += csv_field(name);
  }
  out += '\n';
  return out;
}

std::string csv_row(double time, const std::vector<double>& values) {
  std::string out;
  out.reserve(24 * (values.size() + 1));
  append_number(out, time);
  for (const double v : values) {
    out += ',';
    append_number(out, v);
  }
  out += '\n';
  return out;
}

// ---------------------------------------------------------------------------------------
// manifest.json

Json number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json number_map(const std::map<std::string, double>& m) {
  Json j = Json::object();
  for (const auto& [k, v] : m) j[k] = number_or_null(v);
  return j;
}

/// Typed access to a parsed manifest with errors that name the file and the key.
struct ManifestReader {
  std::string path;

  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    throw IoError(path + ": " + key + ": " + message);
  }

  const Json& member(const Json& object, const std::string& parent, const char* key) const {
    const std::string where = parent.empty() ? key : parent + "." + key;
    if (!object.is_object()) fail(parent, "expected an object");
    const auto it = object.find(key);
    if (it == object.end()) fail(where, "missing");
    return *it;
  }
  std::string string(const Json& object, const std::string& parent, const char* key) const {
    const Json& j = member(object, parent, key);
    if (!j.is_string()) fail(parent + "." + key, "expected a string, got " + j.dump());
    return j.get<std::string>();
  }
  int integer(const Json& object, const std::string& parent, const char* key) const {
    const Json& j = member(object, parent, key);
    if (!j.is_number_integer() || j.get<long long>() < std::numeric_limits<int>::min() ||
        j.get<long long>() > std::numeric_limits<int>::max())
      fail(parent.empty() ? key : parent + "." + key, "expected an integer, got " + j.dump());
    return j.get<int>();
  }
  double number(const Json& j, const std::string& where) const {
    if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();  // how non-finite values are stored
    if (!j.is_number()) fail(where, "expected a number or null, got " + j.dump());
    return j.get<double>();
  }
  double number(const Json& object, const std::string& parent, const char* key) const {
    return number(member(object, parent, key), parent + "." + key);
  }
  std::map<std::string, double> number_map(const Json& object, const std::string& parent, const char* key) const {
    const Json& j = member(object, parent, key);
    const std::string where = parent + "." + key;
    if (!j.is_object()) fail(where, "expected an object, got " + j.dump());
    std::map<std::string, double> out;
    for (const auto& [k, v] : j.items()) out[k] = number(v, where + "." + k);
    return out;
  }
};

Json parse_manifest(const std::string& path) {
  const std::string text = read_file(path);
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw IoError(path + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw IoError(path + ": expected a JSON object at the top level");
  const auto it = j.find("schema_version");
  if (it == j.end() || !it->is_number_integer())
    throw IoError(path + ": schema_version: missing or not an integer; is this an upanel run directory?");
  const long long version = it->get<long long>();
  if (version > kManifestSchemaVersion)
    throw IoError(path + ": schema_version " + std::to_string(version) + " is newer than this upanel reads (" +
                  std::to_string(kManifestSchemaVersion) + "); use the upanel version that wrote the run");
  if (version < 1)
    throw IoError(path + ": schema_version " + std::to_string(version) + " is not valid (expected >= 1)");
  return j;
}

std::string dump_manifest(const Json& j) {
  // replace: a case file that is not valid UTF-8 must not make the manifest unwritable.
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace

// -----------------------------------------------------------------------------------------
// Files

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string tmp = tmp_path_for(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) throw IoError("cannot write " + path + ": " + os_reason(errno));
  try {
    write_all(fd, content.data(), content.size(), path, "write");
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw IoError("cannot write " + path + ": " + os_reason(err));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw IoError("cannot write " + path + " (rename from " + tmp + "): " + os_reason(err));
  }
}

LoadsTable read_loads_csv(const std::string& path) {
  CsvOptions options;
  options.comments = false;
  options.skip_blank = false;
  CsvTable csv;
  try {
    csv = parse_csv(read_file(path), path, options);
  } catch (const CsvError& e) {
    throw IoError(e.what());
  }
  const auto fail = [&](int line, const std::string& message) -> void {
    throw IoError(path + ":" + std::to_string(line) + ": " + message);
  };
  // Trailing blank lines are not rows.
  while (!csv.rows.empty() && csv.rows.back().cells.size() == 1 && csv.rows.back().cells[0].empty())
    csv.rows.pop_back();
  if (csv.header_line == 0 || (csv.header.size() == 1 && csv.header[0].empty()))
    throw IoError(path + ": empty file, expected a header line \"time,...\"");
  if (csv.header_line != 1) fail(csv.header_line, "blank line before the header");

  LoadsTable table;
  if (csv.header[0] != "time") fail(1, "first column is \"" + csv.header[0] + "\", expected \"time\"");
  table.names.assign(csv.header.begin() + 1, csv.header.end());
  {
    std::set<std::string> seen;
    for (const std::string& name : table.names)
      if (!seen.insert(name).second) fail(1, "column \"" + name + "\" appears twice");
  }
  const std::size_t columns = csv.header.size();
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const CsvRow& r = csv.rows[i];
    // The writer ends every row with '\n'; a malformed unterminated last line is an append
    // cut short by a kill. Dropping it keeps an interrupted run readable.
    const bool may_be_torn = i + 1 == csv.rows.size() && !r.terminated;
    try {
      if (r.cells.size() == 1 && r.cells[0].empty()) fail(r.line, "blank line inside the table");
      if (r.cells.size() != columns)
        fail(r.line, std::to_string(r.cells.size()) + " values, expected " + std::to_string(columns) + " (time and " +
                         std::to_string(columns - 1) + " loads, as in the header)");
      std::vector<double> row(columns - 1);
      for (std::size_t c = 0; c < columns; ++c) {
        double value = 0.0;
        if (!parse_number(r.cells[c], value))
          fail(r.line,
               "column " + std::to_string(c + 1) + " (" + csv.header[c] + "): \"" + r.cells[c] + "\" is not a number");
        if (c == 0) {
          table.time.push_back(value);
        } else {
          row[c - 1] = value;
        }
      }
      table.rows.push_back(std::move(row));
    } catch (const IoError&) {
      if (may_be_torn) break;
      throw;
    }
  }
  return table;
}

// -----------------------------------------------------------------------------------------
// Writer

RunDirectoryWriter::RunDirectoryWriter(std::string directory, RunInfo info, std::vector<std::string> load_names)
    : directory_(std::move(directory)), info_(std::move(info)), started_(std::chrono::steady_clock::now()) {
  {
    std::set<std::string> seen{"time"};
    for (const std::string& name : load_names) {
      if (name.find_first_of("\r\n") != std::string::npos)
        throw std::invalid_argument("load name \"" + name + "\" contains a line break");
      if (!seen.insert(name).second)
        throw std::invalid_argument("load name \"" + name + "\" appears twice (or is \"time\")");
    }
  }
  for (const auto& [key, path] : info_.products)
    if (key == "loads" || key == "snapshots")
      throw std::invalid_argument("product key \"" + key + "\" is reserved for the run directory's own files");
  loads_.names = std::move(load_names);

  const fs::path dir(directory_);
  const fs::path snapshots = dir / kSnapshotDir;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError("cannot create run directory " + directory_ + ": " + ec.message());
  fs::create_directories(snapshots, ec);
  if (ec) throw IoError("cannot create run directory " + directory_ + " (its snapshots/): " + ec.message());

  // Files of an earlier run would be listed by nothing but still confuse anyone browsing.
  for (const fs::path& folder : {dir, snapshots}) {
    fs::directory_iterator it(folder, ec);
    if (ec) throw IoError("cannot list " + folder.string() + ": " + ec.message());
    std::vector<fs::path> stale;
    for (const fs::directory_entry& entry : it) {
      const std::string name = entry.path().filename().string();
      if (is_stale_temporary(name) || (folder == snapshots && is_step_file(name))) stale.push_back(entry.path());
    }
    for (const fs::path& p : stale) {
      fs::remove(p, ec);
      if (ec) throw IoError("cannot remove stale " + p.string() + " of an earlier run: " + ec.message());
    }
  }

  write_file_atomic((dir / kLoadsFile).string(), csv_header(loads_.names));
  write_pvd((dir / kPvdFile).string(), pvd_entries_);
  write_progress_manifest();
}

namespace {

/// Keeps the header and the rows of a CSV table whose `time` column is <= t_max (a file
/// without a time column is kept whole). Run tables hold names without commas or quotes.
void truncate_table_after(const fs::path& path, double t_max) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return;
  const std::string text = read_file(path.string());
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) break;  // an unterminated last line is a torn row: drop it
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  if (lines.empty()) return;
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::size_t a = 0;
    while (true) {
      const std::size_t b = line.find(',', a);
      cells.push_back(line.substr(a, b == std::string::npos ? std::string::npos : b - a));
      if (b == std::string::npos) break;
      a = b + 1;
    }
    return cells;
  };
  const std::vector<std::string> header = split(lines.front());
  const auto col = std::find(header.begin(), header.end(), "time");
  if (col == header.end()) return;
  const std::size_t c = static_cast<std::size_t>(col - header.begin());
  std::string out = lines.front() + "\n";
  // Times are written in shortest round-trip form, so equality is exact; the slack only
  // guards against a time recomputed as k * dt.
  const double slack = 1e-12 * std::max(1.0, std::abs(t_max));
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> cells = split(lines[i]);
    if (cells.size() <= c) continue;
    char* endp = nullptr;
    const double t = std::strtod(cells[c].c_str(), &endp);
    if (endp != cells[c].c_str() && t <= t_max + slack) out += lines[i] + "\n";
  }
  write_file_atomic(path.string(), out);
}

}  // namespace

RunDirectoryWriter::RunDirectoryWriter(std::string directory, RunInfo info, std::vector<std::string> load_names,
                                       ResumeFrom from)
    : directory_(std::move(directory)), info_(std::move(info)), started_(std::chrono::steady_clock::now()) {
  const fs::path dir(directory_);
  const RunDirectory old = read_run_directory(directory_);
  loads_.names = std::move(load_names);
  if (old.loads.names != loads_.names)
    throw IoError("cannot resume " + directory_ + ": its loads.csv columns differ from this case's");
  const double slack = 1e-12 * std::max(1.0, std::abs(from.time));
  for (std::size_t i = 0; i < old.loads.time.size(); ++i)
    if (old.loads.time[i] <= from.time + slack) {
      loads_.time.push_back(old.loads.time[i]);
      loads_.rows.push_back(old.loads.rows[i]);
    }
  std::string csv = csv_header(loads_.names);
  for (std::size_t i = 0; i < loads_.time.size(); ++i) csv += csv_row(loads_.time[i], loads_.rows[i]);
  write_file_atomic((dir / kLoadsFile).string(), csv);
  // Snapshots after the resume point are removed; the ones before stay listed.
  std::error_code ec;
  for (const auto& [t, file] : old.snapshots) {
    const fs::path p = dir / file;
    const std::string stem = p.stem().string();  // step_NNNNNN
    const int step = stem.size() > 5 ? std::atoi(stem.c_str() + 5) : -1;
    if (step <= from.step)
      pvd_entries_.emplace_back(t, file);
    else
      fs::remove(p, ec);
  }
  write_pvd((dir / kPvdFile).string(), pvd_entries_);
  for (const auto& [key, file] : old.info.products) {
    if (fs::path(file).extension() != ".csv") continue;
    truncate_table_after(dir / file, from.time);
    tables_.push_back(file);
    bool listed = false;
    for (const auto& [k, v] : info_.products) listed = listed || k == key;
    if (!listed) info_.products.emplace_back(key, file);
  }
  last_step_ = from.step;
  last_time_ = from.time;
  write_progress_manifest();
}

void RunDirectoryWriter::write_step(const Snapshot& snapshot, const std::vector<double>& loads) {
  if (loads.size() != loads_.names.size())
    throw std::invalid_argument("write_step: " + std::to_string(loads.size()) + " loads, expected " +
                                std::to_string(loads_.names.size()) + " (one per load name)");
  if (snapshot.step < 0) throw std::invalid_argument("write_step: negative step " + std::to_string(snapshot.step));
  write_loads(snapshot.time, loads);
  write_snapshot(snapshot);
}

void RunDirectoryWriter::write_snapshot(const Snapshot& snapshot) {
  if (snapshot.step < 0) throw std::invalid_argument("write_snapshot: negative step " + std::to_string(snapshot.step));
  char name[32];
  std::snprintf(name, sizeof(name), "step_%06d.vtp", snapshot.step);
  const std::string relative = std::string(kSnapshotDir) + "/" + name;
  write_vtp((fs::path(directory_) / relative).string(), snapshot);

  bool replaced = false;
  for (auto& entry : pvd_entries_)
    if (entry.second == relative) {
      entry.first = snapshot.time;
      replaced = true;
    }
  if (!replaced) pvd_entries_.emplace_back(snapshot.time, relative);
  write_pvd((fs::path(directory_) / kPvdFile).string(), pvd_entries_);

  last_step_ = snapshot.step;
  body_panels_ = 0;
  wake_panels_ = 0;
  for (Eigen::Index i = 0; i < snapshot.kind.size(); ++i)
    (snapshot.kind(i) == static_cast<int>(PanelKind::Wake) ? wake_panels_ : body_panels_) += 1;
  write_progress_manifest();
}

void RunDirectoryWriter::write_loads(double time, const std::vector<double>& loads) {
  if (loads.size() != loads_.names.size())
    throw std::invalid_argument("write_loads: " + std::to_string(loads.size()) + " loads, expected " +
                                std::to_string(loads_.names.size()) + " (one per load name)");
  append_to_file((fs::path(directory_) / kLoadsFile).string(), csv_row(time, loads));
  loads_.time.push_back(time);
  loads_.rows.push_back(loads);
  last_time_ = time;
  write_progress_manifest();
}

void RunDirectoryWriter::append_table(const std::string& file, const std::vector<std::string>& header,
                                      const std::vector<std::vector<std::string>>& rows) {
  const std::string path = (fs::path(directory_) / file).string();
  std::string out;
  auto append_row = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i) out += ',';
      out += csv_field(cells[i]);
    }
    out += '\n';
  };
  if (std::find(tables_.begin(), tables_.end(), file) == tables_.end()) {
    append_row(header);
    write_file_atomic(path, out);
    out.clear();
    tables_.push_back(file);
    const std::string stem = fs::path(file).stem().string();
    bool listed = false;
    for (const auto& [key, value] : info_.products) listed = listed || key == stem;
    if (!listed) info_.products.emplace_back(stem, file);
  }
  for (const std::vector<std::string>& r : rows) append_row(r);
  if (!out.empty()) append_to_file(path, out);
}

void RunDirectoryWriter::finish(const RunSummary& summary) { write_manifest(summary); }

void RunDirectoryWriter::abandon(RunStatus status, const std::string& message) {
  RunSummary summary;
  summary.status = status;
  summary.steps_completed = static_cast<int>(loads_.time.size());
  summary.message = message;
  summary.body_panels = body_panels_;
  summary.wake_panels = wake_panels_;
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  write_manifest(summary);
}

void RunDirectoryWriter::write_progress_manifest() {
  RunSummary summary;
  summary.status = RunStatus::Interrupted;
  summary.steps_completed = static_cast<int>(loads_.time.size());
  if (loads_.time.empty()) {
    summary.message = "the run has not finished (or was killed) before its first step";
  } else {
    std::string time;
    append_number(time, last_time_);
    summary.message = "the run has not finished (or was killed); manifest last written after " +
                      std::to_string(loads_.time.size()) + " loads row(s)" +
                      (last_step_ >= 0 ? ", snapshot step " + std::to_string(last_step_) : std::string()) +
                      ", t = " + time + " s";
  }
  summary.body_panels = body_panels_;
  summary.wake_panels = wake_panels_;
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  write_manifest(summary);
}

void RunDirectoryWriter::write_manifest(const RunSummary& summary) {
  Json j = Json::object();
  j["schema_version"] = kManifestSchemaVersion;
  j["case"] = {{"name", info_.case_name},
               {"description", info_.case_description},
               {"file", info_.case_file},
               {"yaml", info_.case_yaml}};
  j["versions"] = {{"upanel", info_.upanel_version}, {"git_revision", info_.git_revision}};
  j["run"] = {{"started_utc", info_.started_utc}, {"machine", info_.machine}, {"threads", info_.threads}};
  Json bodies = Json::array();
  for (const auto& pairs : info_.bodies) {
    Json body = Json::object();
    for (const auto& [key, value] : pairs) {
      if (body.contains(key))
        throw std::invalid_argument("RunInfo.bodies: key \"" + key + "\" appears twice in one body");
      body[key] = value;
    }
    bodies.push_back(std::move(body));
  }
  j["bodies"] = std::move(bodies);
  j["summary"] = {{"status", to_string(summary.status)},
                  {"message", summary.message},
                  {"steps_completed", summary.steps_completed},
                  {"body_panels", summary.body_panels},
                  {"wake_panels", summary.wake_panels},
                  {"wall_seconds", number_or_null(summary.wall_seconds)},
                  {"phase_seconds", number_map(summary.phase_seconds)},
                  {"diagnostics", number_map(summary.diagnostics)}};
  j["progress"] = {{"loads_rows", loads_.time.size()}, {"snapshots", pvd_entries_.size()}};
  Json files = {{"loads", kLoadsFile}, {"snapshots", kPvdFile}};
  for (const auto& [key, path] : info_.products) files[key] = path;
  j["files"] = std::move(files);
  write_file_atomic((fs::path(directory_) / kManifestFile).string(), dump_manifest(j));
}

// -----------------------------------------------------------------------------------------
// Reader

RunDirectory read_run_directory(const std::string& directory) {
  const std::string manifest_path = (fs::path(directory) / kManifestFile).string();
  const Json j = parse_manifest(manifest_path);
  const ManifestReader m{manifest_path};

  RunDirectory run;
  run.directory = directory;
  const Json& c = m.member(j, "", "case");
  run.info.case_name = m.string(c, "case", "name");
  run.info.case_description = m.string(c, "case", "description");
  run.info.case_file = m.string(c, "case", "file");
  run.info.case_yaml = m.string(c, "case", "yaml");
  const Json& versions = m.member(j, "", "versions");
  run.info.upanel_version = m.string(versions, "versions", "upanel");
  run.info.git_revision = m.string(versions, "versions", "git_revision");
  const Json& info = m.member(j, "", "run");
  run.info.started_utc = m.string(info, "run", "started_utc");
  run.info.machine = m.string(info, "run", "machine");
  run.info.threads = m.integer(info, "run", "threads");
  const Json& bodies = m.member(j, "", "bodies");
  if (!bodies.is_array()) m.fail("bodies", "expected an array");
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const std::string where = "bodies[" + std::to_string(i) + "]";
    if (!bodies[i].is_object()) m.fail(where, "expected an object");
    std::vector<std::pair<std::string, std::string>> pairs;
    for (const auto& [key, value] : bodies[i].items())
      pairs.emplace_back(key, value.is_string() ? value.get<std::string>() : value.dump());
    run.info.bodies.push_back(std::move(pairs));
  }

  const Json& s = m.member(j, "", "summary");
  try {
    run.summary.status = run_status_from_string(m.string(s, "summary", "status"));
  } catch (const std::invalid_argument& e) {
    m.fail("summary.status", e.what());
  }
  run.summary.message = m.string(s, "summary", "message");
  run.summary.steps_completed = m.integer(s, "summary", "steps_completed");
  run.summary.body_panels = m.integer(s, "summary", "body_panels");
  run.summary.wake_panels = m.integer(s, "summary", "wake_panels");
  run.summary.wall_seconds = m.number(s, "summary", "wall_seconds");
  run.summary.phase_seconds = m.number_map(s, "summary", "phase_seconds");
  run.summary.diagnostics = m.number_map(s, "summary", "diagnostics");

  const Json& files = m.member(j, "", "files");
  if (!files.is_object()) m.fail("files", "expected an object");
  std::error_code root_ec;
  const fs::path root = fs::weakly_canonical(fs::absolute(directory), root_ec);
  // Where the directory cannot be resolved, reading its files reports why.
  const auto outside = [&](const std::string& relative) {
    return root_ec ? std::string() : outside_root(root, relative);
  };
  for (const auto& [key, value] : files.items()) {
    if (!value.is_string()) m.fail("files." + key, "expected a path string, got " + value.dump());
    if (const std::string why = outside(value.get<std::string>()); !why.empty()) m.fail("files." + key, why);
    if (key != "loads" && key != "snapshots") run.info.products.emplace_back(key, value.get<std::string>());
  }
  const std::string loads_file = m.string(files, "files", "loads");
  const std::string pvd_file = m.string(files, "files", "snapshots");

  run.loads = read_loads_csv((fs::path(directory) / loads_file).string());
  if (run.summary.status == RunStatus::Interrupted) {
    // Rows appended after the last manifest may be torn; the manifest knows the complete ones.
    const auto progress = j.find("progress");
    if (progress != j.end() && progress->is_object() && progress->contains("loads_rows") &&
        (*progress)["loads_rows"].is_number_unsigned()) {
      const std::size_t rows = (*progress)["loads_rows"].get<std::size_t>();
      if (rows < run.loads.time.size()) {
        run.loads.time.resize(rows);
        run.loads.rows.resize(rows);
      }
    }
  }

  const fs::path pvd_dir = fs::path(pvd_file).parent_path();
  for (const auto& [time, file] : read_pvd((fs::path(directory) / pvd_file).string())) {
    const std::string relative = (pvd_dir / file).lexically_normal().generic_string();
    if (const std::string why = outside(relative); !why.empty())
      throw IoError((fs::path(directory) / pvd_file).string() + ": snapshot '" + file + "': " + why);
    run.snapshots.emplace_back(time, relative);
  }
  return run;
}

std::string outside_run_directory(const std::string& directory, const std::string& relative) {
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(fs::absolute(directory), ec);
  if (ec) return "";  // the directory itself cannot be resolved: reading it reports why
  return outside_root(root, relative);
}

void record_products(const std::string& directory, const std::vector<std::pair<std::string, std::string>>& products) {
  const std::string path = (fs::path(directory) / kManifestFile).string();
  Json j = parse_manifest(path);
  Json& files = j["files"];
  if (!files.is_object()) throw IoError(path + ": files: expected an object");
  for (const auto& [key, file] : products) {
    if (key == "loads" || key == "snapshots")
      throw std::invalid_argument("product key \"" + key + "\" is reserved for the run directory's own files");
    files[key] = file;
  }
  write_file_atomic(path, dump_manifest(j));
}

}  // namespace upanel::snapshot
