// For harnesses whose parser reads a file by name: the input written to a file of the given
// name in a directory of this process's own ($TMPDIR or /tmp), rewritten for every input and
// removed when the process exits.
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace arcsym::fuzz {

struct InputDir {
  std::string dir;
  std::string file;  ///< the one file written there (a harness writes one name)
  InputDir() {
    const char* tmp = std::getenv("TMPDIR");
    dir = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/arcsym-fuzz-" +
          std::to_string(::getpid());
    ::mkdir(dir.c_str(), 0700);
  }
  ~InputDir() {
    if (!file.empty()) ::unlink(file.c_str());
    ::rmdir(dir.c_str());
  }
};

inline std::string write_input(const char* name, const std::uint8_t* data, std::size_t size) {
  static InputDir d;
  d.file = d.dir + "/" + name;
  std::FILE* f = std::fopen(d.file.c_str(), "wb");
  if (f == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return d.file;
}

}  // namespace arcsym::fuzz
