// Exit codes of the upanel command (documented in README.md and `upanel --help`).
#pragma once

namespace upanel::app {

enum ExitCode : int {
  kExitOk = 0,             ///< finished normally
  kExitRunFailed = 1,      ///< the run ended abnormally (numerical failure); outputs so far kept
  kExitBadInput = 2,       ///< bad case file, mesh, airfoil file or command-line value; nothing written
  kExitIoError = 3,        ///< a file could not be read or written
  kExitInternalError = 4,  ///< a bug: please report it with the case file
};

}  // namespace upanel::app
