#include "common/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <system_error>

#include "common/errors.hpp"

namespace upanel {

namespace {

std::string os_reason(int error) { return std::error_code(error, std::generic_category()).message(); }

/// What a stat result says about reading the file as input, "" when it is a regular file
/// within the size limit.
std::string type_problem(const struct stat& st) {
  if (S_ISDIR(st.st_mode)) return "is a directory, expected a file";
  if (S_ISFIFO(st.st_mode)) return "is a FIFO (named pipe), not a regular file; expected a file (a pipe would block)";
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode))
    return "is a device, not a regular file; expected a file (a device may never end)";
  if (S_ISSOCK(st.st_mode)) return "is a socket, not a regular file; expected a file";
  if (!S_ISREG(st.st_mode)) return "is not a regular file; expected a file";
  const std::uintmax_t size = static_cast<std::uintmax_t>(st.st_size);
  if (size > max_input_bytes())
    return "is " + describe_bytes(static_cast<double>(size)) + ", above the limit of " +
           describe_bytes(static_cast<double>(max_input_bytes())) +
           " for input files (raise it with the environment variable UPANEL_MAX_INPUT_MB)";
  return "";
}

}  // namespace

std::string input_file_problem(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return errno == ENOENT ? "no such file" : os_reason(errno);
  return type_problem(st);
}

std::string read_file(const std::string& path) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw IoError("cannot read " + path + ": " + os_reason(errno));
  std::string content;
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    throw IoError("cannot read " + path + ": " + os_reason(err));
  }
  if (const std::string why = type_problem(st); !why.empty()) {
    ::close(fd);
    throw IoError("cannot read " + path + ": " + why);
  }
  if (st.st_size > 0) content.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof(buf));
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw IoError("cannot read " + path + ": " + os_reason(err));
    }
    if (n == 0) break;
    content.append(buf, static_cast<std::size_t>(n));
    if (content.size() > max_input_bytes()) {  // a file that grows while it is read
      ::close(fd);
      throw IoError("cannot read " + path + ": it grew beyond the limit of " +
                    describe_bytes(static_cast<double>(max_input_bytes())) +
                    " for input files while being read (UPANEL_MAX_INPUT_MB raises the limit)");
    }
  }
  ::close(fd);
  return content;
}

}  // namespace upanel
