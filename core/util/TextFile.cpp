// SPDX-License-Identifier: Apache-2.0
#include "util/TextFile.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace wb::util {

bool writeFileAtomically(const std::string& path, const std::string& text, std::string& error) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    error = path + ": cannot be written (" + std::strerror(errno) + ")";
    return false;
  }
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  const int writeErrno = done == text.size() ? 0 : (errno ? errno : ENOSPC);
  const bool synced = writeErrno == 0 && ::fsync(fd) == 0;
  const int syncErrno = synced ? 0 : errno;
  ::close(fd);
  if (!synced) {
    std::remove(tmp.c_str());
    error = path + ": writing failed (" + std::strerror(writeErrno ? writeErrno : syncErrno) + ")";
    return false;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    error = path + ": cannot be replaced (" + std::strerror(e) + ")";
    return false;
  }
  return true;
}

}  // namespace wb::util
