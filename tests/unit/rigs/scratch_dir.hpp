// A scratch directory of the test process's own, for the files a test writes: made once per
// process with mkdtemp, removed at exit. ctest runs every test case as a process of its own and
// runs them in parallel (and other build trees may run the same tests at the same time), so a
// fixed name under /tmp would let two tests overwrite each other's files.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace arcsym::testing {

/// This process's scratch directory (created on first use).
inline const std::filesystem::path& scratch_dir() {
  struct Dir {
    std::filesystem::path path;
    Dir() {
      std::string t = (std::filesystem::temp_directory_path() / "arcsym-test.XXXXXX").string();
      if (::mkdtemp(t.data()) == nullptr) {
        ADD_FAILURE() << "mkdtemp " << t << " failed";
        std::abort();
      }
      path = t;
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

/// text written to NAME in the scratch directory; its path.
inline std::string write_scratch_file(const std::string& name, const std::string& text) {
  const std::string path = (scratch_dir() / name).string();
  std::ofstream(path) << text;
  return path;
}

/// The message of the std::runtime_error f() throws, or "" when it throws none.
template <class F>
std::string runtime_error_of(F f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace arcsym::testing
