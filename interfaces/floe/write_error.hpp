// Why a write failed, from errno, for the one-line messages that name the file (results.h5,
// field files, checkpoints, summary.json): " (File too large); the disk is full or a file-size
// limit was hit", " (Permission denied)", or "" when errno says nothing.
#pragma once

#include <cerrno>
#include <cstring>
#include <string>

namespace floe {

inline std::string writeErrorReason(int e) {
  if (!e) return "";
  return std::string(" (") + std::strerror(e) + ")" +
         (e == ENOSPC || e == EFBIG || e == EDQUOT ? "; the disk is full or a file-size limit was hit" : "");
}

}  // namespace floe
