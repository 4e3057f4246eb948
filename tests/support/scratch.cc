#include "support/scratch.h"

#include <cstdio>
#include <cstdlib>
#include <unistd.h>

namespace echoloc::testing {
namespace {

namespace fs = std::filesystem;

class ScratchDir {
 public:
  explicit ScratchDir(const std::string& what) {
    std::string pattern = (fs::temp_directory_path() / ("echoloc " + what + " XXXXXX")).string();
    if (!::mkdtemp(pattern.data())) {
      std::perror("mkdtemp");
      std::abort();
    }
    dir_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

}  // namespace

const fs::path& scratch_dir(const std::string& what) {
  static const ScratchDir dir(what);
  return dir.dir();
}

}  // namespace echoloc::testing
