#include "core/files.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace plan3d {

void writeFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& write,
                     const std::string& what) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw InputError(what, path, "cannot create the folder: " + ec.message());
  }
  const fs::path tmp = target.string() + ".tmp";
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
