#include "solver/snapshot/ownership.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "common/errors.hpp"
#include "common/file_io.hpp"
#include "solver/snapshot/run_dir.hpp"
#include "solver/snapshot/tables.hpp"
#include "solver/snapshot/validation_file.hpp"

namespace upanel::snapshot {

namespace fs = std::filesystem;

namespace {

std::string& stored_command_line() {
  static std::string line = "upanel";
  return line;
}

std::string kind_text(DirectoryKind kind) { return kind == DirectoryKind::Run ? "run" : "sweep"; }

/// Reads the marker: kind and case name; false when it is not upanel's marker.
bool read_marker(const fs::path& file, DirectoryKind& kind, std::string& case_name) {
  std::ifstream in(file);
  std::string first, second;
  if (!std::getline(in, first) || !std::getline(in, second)) return false;
  if (first == "upanel run directory") {
    kind = DirectoryKind::Run;
  } else if (first == "upanel sweep directory") {
    kind = DirectoryKind::Sweep;
  } else {
    return false;
  }
  if (second.rfind("case ", 0) != 0) return false;
  case_name = second.substr(5);
  return true;
}

/// A manifest.json that upanel wrote before run directories carried a marker: its case name.
bool read_legacy_manifest(const fs::path& file, std::string& case_name) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec) || fs::file_size(file, ec) > (64u << 20)) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(read_file(file.string()));
    if (!j.contains("schema_version") || !j.contains("versions") || !j["versions"].contains("upanel")) return false;
    case_name = j.at("case").at("name").get<std::string>();
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

/// Closes `fd`, the lock file of `dir` that another process holds, and throws the IoError
/// naming that holder (the pid and command it wrote into the file).
[[noreturn]] void throw_in_use(const std::string& dir, int fd) {
  std::string holder;
  char buffer[4096];
  const ssize_t n = ::pread(fd, buffer, sizeof buffer - 1, 0);
  if (n > 0) holder.assign(buffer, static_cast<std::size_t>(n));
  ::close(fd);
  std::istringstream lines(holder);
  std::string pid, cmd;
  std::getline(lines, pid);
  std::getline(lines, cmd);
  throw IoError(dir + " is in use by another upanel (" + (pid.empty() ? std::string("pid unknown") : pid) +
                (cmd.empty() ? "" : ": " + cmd) +
                "); wait for it to finish, or write elsewhere (two writers would mix their files)");
}

}  // namespace

void set_command_line(int argc, const char* const* argv) {
  std::string line = "upanel";
  for (int i = 1; i < argc; ++i) line += std::string(" ") + argv[i];
  stored_command_line() = line;
}

const std::string& command_line() { return stored_command_line(); }

DirectoryOwner inspect_directory(const std::string& dir) {
  DirectoryOwner o;
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(dir, ec);
  if (ec || status.type() == fs::file_type::not_found) return o;
  if (fs::is_symlink(status) ? !fs::is_directory(dir, ec) : !fs::is_directory(status)) {
    o.state = DirectoryOwner::State::NotDirectory;
    return o;
  }
  const fs::path path(dir);
  if (read_marker(path / kMarkerFile, o.kind, o.case_name)) {
    o.state = DirectoryOwner::State::Owned;
    return o;
  }
  if (read_legacy_manifest(path / kManifestFile, o.case_name)) {
    o.state = DirectoryOwner::State::Owned;
    o.kind = DirectoryKind::Run;
    return o;
  }
  fs::directory_iterator it(path, ec);
  if (ec) throw IoError("cannot list " + dir + ": " + ec.message());
  std::set<std::string> names;
  for (const fs::directory_entry& e : it) names.insert(e.path().filename().string());
  // A lock file alone is what a refused or killed claim leaves: the directory is still empty.
  names.erase(kLockFile);
  if (names.empty()) {
    o.state = DirectoryOwner::State::Empty;
    return o;
  }
  o.state = DirectoryOwner::State::Foreign;
  for (const std::string& n : names) {
    if (o.sample.size() == 4) break;
    o.sample.push_back(n);
  }
  if (names.size() > 4) o.sample.push_back("... " + std::to_string(names.size()) + " entries in all");
  return o;
}

std::string claim_refusal(const std::string& dir, const DirectoryOwner& owner, DirectoryKind kind,
                          const std::string& case_name, bool force) {
  using State = DirectoryOwner::State;
  switch (owner.state) {
    case State::Absent:
    case State::Empty: return "";
    case State::NotDirectory:
      return quoted(dir) + " exists and is not a directory; expected a new or empty directory for the " +
             kind_text(kind) + " (choose another path)";
    case State::Foreign: {
      std::string names;
      for (const std::string& n : owner.sample) names += (names.empty() ? "" : ", ") + n;
      return quoted(dir) + " is not empty (it holds " + names + ") and upanel did not write it; expected a new or " +
             "empty directory, or one upanel wrote: upanel never replaces files it did not write (choose another " +
             "path)";
    }
    case State::Owned: break;
  }
  if (owner.kind != kind)
    return quoted(dir) + " is a " + kind_text(owner.kind) + " directory of case '" + owner.case_name +
           "'; expected a new or empty directory, or a " + kind_text(kind) + " directory (choose another path)";
  if (owner.case_name != case_name && !force)
    return quoted(dir) + " is the " + kind_text(kind) + " directory of case '" + owner.case_name + "', not of '" +
           case_name + "'; choose another path, or pass --force to replace it";
  return "";
}

void require_claimable(const std::string& dir, DirectoryKind kind, const std::string& case_name, bool force,
                       const std::string& field) {
  const std::string why = claim_refusal(dir, inspect_directory(dir), kind, case_name, force);
  if (!why.empty()) throw InputError(InputProblem{"", 0, 0, field, why});
}

DirectoryLock::DirectoryLock(const std::string& dir, const std::string& command, bool writes) {
  const std::string path = (fs::path(dir) / kLockFile).string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0 && !writes && (errno == EACCES || errno == EROFS || errno == EPERM)) return;
  if (fd_ < 0) throw IoError("cannot open the lock file " + path + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const int fd = fd_;
    fd_ = -1;
    if (error == EWOULDBLOCK) throw_in_use(dir, fd);
    ::close(fd);
    throw IoError("cannot lock " + path + ": " + std::strerror(error));
  }
  const std::string text = "pid " + std::to_string(::getpid()) + "\n" + command + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
    const int error = errno;
    ::close(fd_);
    fd_ = -1;
    throw IoError("cannot write the lock file " + path + ": " + std::strerror(error));
  }
}

void require_unlocked(const std::string& dir) {
  const std::string path = (fs::path(dir) / kLockFile).string();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) return;  // no lock file: nobody has claimed it yet
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK) throw_in_use(dir, fd);
  ::close(fd);  // releases the probe's lock at once
}

DirectoryLock::DirectoryLock(DirectoryLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the flock
}

DirectoryLock claim_directory(const std::string& dir, DirectoryKind kind, const std::string& case_name, bool force,
                              const std::string& field, const std::string& command) {
  const DirectoryOwner before = inspect_directory(dir);
  const std::string why = claim_refusal(dir, before, kind, case_name, force);
  if (!why.empty()) throw InputError(InputProblem{"", 0, 0, field, why});
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError("cannot create " + kind_text(kind) + " directory " + dir + ": " + ec.message());
  DirectoryLock lock(dir, command);
  // Checked again under the lock: another process may have claimed it since.
  const DirectoryOwner now = inspect_directory(dir);
  const std::string still = claim_refusal(dir, now, kind, case_name, force);
  if (!still.empty()) throw InputError(InputProblem{"", 0, 0, field, still});
  if (now.state == DirectoryOwner::State::Owned && kind == DirectoryKind::Run) remove_earlier_run(dir);
  const fs::path marker = fs::path(dir) / kMarkerFile;
  if (now.state != DirectoryOwner::State::Owned || now.case_name != case_name || !fs::exists(marker)) {
    const std::string text = "upanel " + kind_text(kind) + " directory\ncase " + case_name + "\n";
    std::ofstream out(marker, std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw IoError("cannot write " + marker.string() + ": " + std::strerror(errno));
  }
  return lock;
}

void remove_earlier_run(const std::string& dir) {
  const fs::path root(dir);
  std::set<fs::path> files;
  std::set<fs::path> folders;
  for (const char* name :
       {kManifestFile, kLoadsFile, kPvdFile, kSectionsFile, kProbesFile, kValidationFile, kReportFile})
    files.insert(root / name);
  // The manifest's products (frames folders, animations), when it can be read.
  try {
    const nlohmann::json j = nlohmann::json::parse(read_file((root / kManifestFile).string()));
    if (j.contains("files") && j["files"].is_object())
      for (const auto& [key, value] : j["files"].items()) {
        if (!value.is_string()) continue;
        const fs::path rel = fs::path(value.get<std::string>()).lexically_normal();
        // Only names inside the directory: a manifest is a file anyone may have edited.
        if (rel.empty() || rel.is_absolute() || *rel.begin() == "..") continue;
        (key == "frames" || key.rfind("frames.", 0) == 0 ? folders : files).insert(root / rel);
      }
  } catch (const std::exception&) {
  }
  folders.insert(root / kSnapshotDir);
  folders.insert(root / "frames");
  std::error_code ec;
  for (fs::directory_iterator it(root, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const bool reference = name.rfind("reference_", 0) == 0 && it->path().extension() == ".csv";
    const bool animation = name.rfind("animation", 0) == 0 && it->path().extension() == ".mp4";
    if (reference || animation) files.insert(it->path());
  }
  for (const fs::path& f : files) {
    if (fs::is_symlink(fs::symlink_status(f, ec)) || fs::is_regular_file(fs::symlink_status(f, ec))) {
      fs::remove(f, ec);
      if (ec) throw IoError("cannot remove " + f.string() + " of the earlier run: " + ec.message());
    }
  }
  // Folders: only what a run writes into them (step_*.vtp, step_*.png, frames/NAME/), then the
  // folder itself when that left it empty.
  const auto written_by_run = [](const fs::path& p) {
    const std::string n = p.filename().string();
    return n.rfind("step_", 0) == 0 && (p.extension() == ".vtp" || p.extension() == ".png");
  };
  std::function<void(const fs::path&, int)> clear = [&](const fs::path& folder, int depth) {
    if (!fs::is_directory(fs::symlink_status(folder, ec))) return;
    std::vector<fs::path> entries;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) entries.push_back(it->path());
    for (const fs::path& p : entries) {
      if (fs::is_directory(fs::symlink_status(p, ec))) {
        if (depth == 0) clear(p, 1);
      } else if (written_by_run(p)) {
        fs::remove(p, ec);
        if (ec) throw IoError("cannot remove " + p.string() + " of the earlier run: " + ec.message());
      }
    }
    if (fs::is_empty(folder, ec)) fs::remove(folder, ec);
  };
  for (const fs::path& f : folders) clear(f, 0);
}

}  // namespace upanel::snapshot
