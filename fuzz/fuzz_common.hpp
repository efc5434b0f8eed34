// Shared pieces of the libFuzzer targets: the input as a file, for readers that take a path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <set>
#include <string>
#include <unistd.h>

namespace upanel::fuzz {

/// The per-process files written so far; removed when the fuzzer exits.
struct InputFiles {
  std::set<std::string> paths;
  ~InputFiles() {
    for (const std::string& p : paths) std::remove(p.c_str());
  }
};

/// Writes the fuzz input to a file named after this process and `suffix` (readers choose the
/// format by extension) and returns its path. /dev/shm when writable: it is written every run.
inline std::string input_file(const std::uint8_t* data, std::size_t size, const char* suffix) {
  static InputFiles files;
  static const std::string prefix = std::string(access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp") +
                                    "/upanel_fuzz_" + std::to_string(getpid());
  std::string path = prefix + suffix;
  files.paths.insert(path);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) __builtin_trap();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) __builtin_trap();
  std::fclose(f);
  return path;
}

}  // namespace upanel::fuzz
