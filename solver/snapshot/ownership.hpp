// Who owns a directory upanel writes into. A case file is something people mail to each other,
// so where it writes is untrusted: upanel writes only into directories it made its own (new,
// empty, or carrying its marker), and one writer at a time holds a directory's lock.
#pragma once

#include <string>
#include <vector>

namespace upanel::snapshot {

/// The marker of a directory upanel owns: two lines, "upanel run directory" (or "upanel sweep
/// directory") and "case NAME". Written once when the directory is claimed, never rewritten.
inline constexpr const char* kMarkerFile = ".upanel";
/// The file a writer holds an exclusive flock(2) on; it holds the holder's pid and command.
inline constexpr const char* kLockFile = ".upanel.lock";

enum class DirectoryKind { Run, Sweep };

/// What a path is to upanel, found without writing anything.
struct DirectoryOwner {
  enum class State {
    Absent,       ///< nothing there: it will be made
    Empty,        ///< an empty directory
    Owned,        ///< upanel's marker (or a manifest.json of an upanel run from before markers)
    Foreign,      ///< a directory holding files upanel did not write
    NotDirectory  ///< a file, device, FIFO, ... of that name
  };
  State state = State::Absent;
  DirectoryKind kind = DirectoryKind::Run;  ///< when Owned
  std::string case_name;                    ///< when Owned
  std::vector<std::string> sample;          ///< when Foreign: up to four names found in it
};

/// Inspects `dir`. Throws IoError when it exists but cannot be listed.
[[nodiscard]] DirectoryOwner inspect_directory(const std::string& dir);

/// Why `dir` may not become a `kind` directory of case `case_name`, or "" when it may: it is
/// new, empty, or upanel's own directory of that kind for the same case; of another case only
/// with `force`. A foreign directory is refused whatever `force` says: upanel never replaces
/// files it did not write.
[[nodiscard]] std::string claim_refusal(const std::string& dir, const DirectoryOwner& owner, DirectoryKind kind,
                                        const std::string& case_name, bool force);

/// Throws InputError (field `field`, e.g. "--out" or "output.directory") with claim_refusal's
/// reason when `dir` may not be claimed. Writes nothing: call it before the work starts.
void require_claimable(const std::string& dir, DirectoryKind kind, const std::string& case_name, bool force,
                       const std::string& field);

/// Throws DirectoryLock's IoError when another process holds the lock of `dir` now; takes
/// nothing. A run checks this before its set-up, so a second writer learns at once.
void require_unlocked(const std::string& dir);

/// Holds the exclusive lock of a directory upanel owns, for the lifetime of the object.
class DirectoryLock {
 public:
  /// Locks `dir` (flock on dir/.upanel.lock, created when missing) and records this process's
  /// pid and `command` in the lock file. Throws IoError naming the holder's pid and command
  /// when another process holds the lock, and when the lock file cannot be opened. A reader
  /// (`writes` false: a report written elsewhere) of a directory it may not write goes on
  /// unlocked: no writer of the same permissions could be there.
  DirectoryLock(const std::string& dir, const std::string& command, bool writes = true);
  ~DirectoryLock();
  DirectoryLock(DirectoryLock&& other) noexcept;
  DirectoryLock& operator=(DirectoryLock&&) = delete;
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

/// Claims `dir` as a `kind` directory of case `case_name` (require_claimable's rule, checked
/// again), creating it and its marker, then locks it for `command`. In a run directory that an
/// earlier run of upanel wrote, the files that run wrote are removed after the lock is taken
/// (remove_earlier_run), so no earlier report or frame sits beside the new data. Throws
/// InputError (refused), IoError (cannot create, locked by another process).
[[nodiscard]] DirectoryLock claim_directory(const std::string& dir, DirectoryKind kind, const std::string& case_name,
                                            bool force, const std::string& field, const std::string& command);

/// Removes what an earlier run wrote into the run directory `dir`: the files its manifest
/// lists, the fixed names of a run directory (manifest.json, loads.csv, snapshots.pvd, the
/// tables, validation and reference files, report.html), snapshots/step_*.vtp, frame folders'
/// step_*.png and animations; folders left empty are removed. Other files are kept. Call with
/// the lock held. Throws IoError.
void remove_earlier_run(const std::string& dir);

/// The command line of this process as one string ("upanel run case.yaml --out r"), for lock
/// files and messages; set once by main.
void set_command_line(int argc, const char* const* argv);
[[nodiscard]] const std::string& command_line();

}  // namespace upanel::snapshot
