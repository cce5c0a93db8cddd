#ifndef DOORNAV_CORE_FILE_UTIL_H_
#define DOORNAV_CORE_FILE_UTIL_H_

#include <string>

namespace doornav {

// Writes `content` to `path` so that a crash leaves either the old file or the
// new one, never a torn file: the bytes go to a temporary file beside it, are
// flushed to disk, and the temporary is renamed over `path`.
// Throws InputError naming the path when it cannot be written.
void WriteFileAtomic(const std::string& path, const std::string& content);

// Reads a whole file; throws InputError naming the path when it cannot.
std::string ReadFile(const std::string& path);

// `relative` resolved against the folder holding `anchor_file` (absolute
// paths are returned unchanged).
std::string ResolveRelative(const std::string& anchor_file, const std::string& relative);

}  // namespace doornav

#endif  // DOORNAV_CORE_FILE_UTIL_H_
