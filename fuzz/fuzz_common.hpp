// Shared pieces of the libFuzzer targets: the input as a file, for readers that take a path.
#pragma once

#include <unistd.h>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace upanel::fuzz {

/// The per-process files written so far, one per suffix; removed when the fuzzer exits.
struct InputFiles {
  std::vector<std::pair<const char*, std::string>> paths;
  ~InputFiles() {
    for (const auto& p : paths) std::remove(p.second.c_str());
  }
};

/// Writes the fuzz input to a file named after this process and `suffix` (readers choose the
/// format by extension) and returns its path. /dev/shm when writable: it is written every run.
///
/// A fixed seed gives the same run only if the code sees the same bytes: libFuzzer adds the
/// operands of string comparisons to its dictionary, so the path (process id) is never compared
/// here (suffixes are found by pointer), and the id is zero-padded to a fixed length (messages
/// copy the path; a longer one would take other branches). ASLR must be off too: the ctest
/// commands run the fuzzers under `setarch -R` (fuzz/CMakeLists.txt).
inline std::string input_file(const std::uint8_t* data, std::size_t size, const char* suffix) {
  static InputFiles files;
  static const std::string prefix = [] {
    char pid[32];
    std::snprintf(pid, sizeof pid, "%010ld", static_cast<long>(getpid()));
    return std::string(access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp") + "/upanel_fuzz_" + pid;
  }();
  const std::string* path = nullptr;
  for (const auto& p : files.paths)
    if (p.first == suffix) path = &p.second;
  if (path == nullptr) path = &files.paths.emplace_back(suffix, prefix + suffix).second;
  std::FILE* f = std::fopen(path->c_str(), "wb");
  if (f == nullptr) __builtin_trap();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) __builtin_trap();
  std::fclose(f);
  return *path;
}

}  // namespace upanel::fuzz
