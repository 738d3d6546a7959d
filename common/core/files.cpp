#include "core/files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace plan3d {

namespace {
// Makes the target's folder; returns the temporary file beside it, whose rename makes a write whole.
std::string tempFileFor(const std::string& path, const std::string& what) {
  const std::filesystem::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    std::filesystem::create_directories(target.parent_path(), ec);
    if (ec) throw InputError(what, path, "cannot create the folder: " + ec.message());
  }
  return target.string() + ".tmp";
}
}  // namespace

void writeFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& write,
                     const std::string& what) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  const fs::path tmp = tempFileFor(path, what);
  try {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(what, path, "cannot open for writing");
    write(out);
    out.flush();
    if (!out) throw InputError(what, path, "write failed (disk full?)");
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(what, path, "cannot move the written file into place: " + ec.message());
  }
}

void writeFileDurably(const std::string& path, const std::string& bytes, const std::string& what) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  const std::string tmp = tempFileFor(path, what);
  auto fail = [&](const std::string& doing) {
    const std::string why = std::strerror(errno);
    fs::remove(tmp, ec);
    throw InputError(what, path, doing + ": " + why);
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot open " + tmp + " for writing");
  for (size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = errno;
      ::close(fd);
      errno = e;
      fail("write failed (disk full?)");
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    errno = e;
    fail("cannot sync the written file to disk");
  }
  if (::close(fd) != 0) fail("cannot close the written file");
  if (::rename(tmp.c_str(), target.c_str()) != 0) fail("cannot move the written file into place");
  // The rename is on disk once the folder is.
  const std::string folder = target.has_parent_path() ? target.parent_path().string() : ".";
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  const bool synced = dir >= 0 && ::fsync(dir) == 0;
  if (dir >= 0) ::close(dir);
  if (!synced) throw InputError(what, path, "cannot sync its folder (the rename) to disk: " + std::string(std::strerror(errno)));
}

std::string readFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(what, path, "no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(what, path, "cannot open for reading");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TempFolder::TempFolder(const std::string& prefix) {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/" + prefix + "-XXXXXX";
  if (!mkdtemp(pattern.data())) throw InputError("temporary folder", pattern, std::strerror(errno));
  path_ = pattern;
}

TempFolder::~TempFolder() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace plan3d
