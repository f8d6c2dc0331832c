// SPDX-License-Identifier: Apache-2.0
#include "encoder/SerialPort.hpp"

// termios2 lives in the kernel's headers, which clash with glibc's <termios.h>: this file
// uses only the kernel's.
#include <asm/termbits.h>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace wb::encoder {

bool SerialPort::open(const std::string& device, int baud, std::string& error) {
  close();
  const std::string what = "serial port " + device;
  if (baud <= 0) {
    error = what + ": the bit rate must be > 0";
    return false;
  }
  struct stat st {};
  if (::stat(device.c_str(), &st) != 0) {
    error = what + ": " +
            (errno == ENOENT ? std::string("no such device (is the RS-485 adapter plugged in?)") : std::strerror(errno));
    return false;
  }
  if (!S_ISCHR(st.st_mode)) {
    error = what + ": not a character device, so not a serial port";
    return false;
  }
  const int fd = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    error = what + ": " +
            (e == EACCES  ? std::string("permission denied (is the user in the 'dialout' group?)")
             : e == EBUSY ? std::string("busy (another program has it open)")
                          : std::strerror(e));
    return false;
  }
  termios2 t{};
  if (::ioctl(fd, TCGETS2, &t) != 0) {
    error = what + ": not a serial port (" + std::strerror(errno) + ")";
    ::close(fd);
    return false;
  }
  // Raw 8N1, no flow control, the rate given as a number.
  t.c_iflag &= ~static_cast<tcflag_t>(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL | IXON | IXOFF | IXANY);
  t.c_oflag &= ~static_cast<tcflag_t>(OPOST);
  t.c_lflag &= ~static_cast<tcflag_t>(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS | CBAUD);
  t.c_cflag |= CS8 | CREAD | CLOCAL | BOTHER;
  t.c_ispeed = static_cast<speed_t>(baud);
  t.c_ospeed = static_cast<speed_t>(baud);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  termios2 back{};
  if (::ioctl(fd, TCSETS2, &t) != 0 || ::ioctl(fd, TCGETS2, &back) != 0) {
    error = what + ": the driver refused " + std::to_string(baud) + " bit/s 8N1 (" + std::strerror(errno) + ")";
    ::close(fd);
    return false;
  }
  ::ioctl(fd, TCFLSH, TCIOFLUSH);
  fd_ = fd;
  device_ = device;
  baud_ = baud;
  return true;
}

void SerialPort::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SerialPort::write(const std::uint8_t* data, std::size_t n) noexcept {
  while (n > 0) {
    const ssize_t w = ::write(fd_, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN) {
        pollfd p{fd_, POLLOUT, 0};
        if (::poll(&p, 1, 10) <= 0) return false;
        continue;
      }
      return false;
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

long SerialPort::read(std::uint8_t* buf, std::size_t cap, std::int64_t timeoutNs) noexcept {
  pollfd p{fd_, POLLIN, 0};
  timespec ts{static_cast<time_t>(timeoutNs / 1000000000), static_cast<long>(timeoutNs % 1000000000)};
  const int r = ::ppoll(&p, 1, &ts, nullptr);
  if (r == 0) return 0;
  if (r < 0) return errno == EINTR ? 0 : -1;
  if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) return -1;
  const ssize_t n = ::read(fd_, buf, cap);
  if (n < 0) return errno == EAGAIN || errno == EINTR ? 0 : -1;
  return static_cast<long>(n);
}

}  // namespace wb::encoder
