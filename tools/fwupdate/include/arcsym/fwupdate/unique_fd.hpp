#pragma once
// A file descriptor closed when it goes out of scope: the update tools' sockets and files.
#include <unistd.h>

namespace arcsym::fwupdate {

struct UniqueFd {
  int fd = -1;
  UniqueFd() = default;
  explicit UniqueFd(int f) : fd(f) {}
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  ~UniqueFd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace arcsym::fwupdate
