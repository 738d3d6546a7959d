#pragma once
/// File helpers: every output file is written whole or not at all.

#include <functional>
#include <ostream>
#include <string>

namespace plan3d {

/// Writes `path` through `write` into a temporary file beside it, then renames it into place, so
/// that a failure never leaves a partial file. Creates missing parent folders. Throws InputError
/// (field `what`) when the file cannot be written.
void writeFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& write,
                     const std::string& what = "output file");

/// As writeFileAtomic, and on disk when it returns: the temporary file is fsynced before the
/// rename and its folder after it, so that a crash or power loss leaves the old file or the new
/// one, whole (a rename alone can reach the disk before the data it names).
void writeFileDurably(const std::string& path, const std::string& bytes, const std::string& what = "output file");

/// Reads a whole file; throws InputError (field `what`) if it is missing or unreadable.
std::string readFile(const std::string& path, const std::string& what = "input file");

/// A private folder (mkdtemp under $TMPDIR or /tmp), removed with everything in it when destroyed.
class TempFolder {
 public:
  explicit TempFolder(const std::string& prefix);
  ~TempFolder();
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace plan3d
