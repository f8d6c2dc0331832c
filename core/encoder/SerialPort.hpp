// SPDX-License-Identifier: Apache-2.0
#pragma once
// A serial port at an arbitrary bit rate (the RV-2F's encoder bus runs at 2 500 000 bit/s,
// which no B-constant names): termios2 with BOTHER, raw 8N1, non-blocking reads with a
// timeout. Opening says in a sentence what is wrong: no such device, no permission, not a
// serial port, a rate the driver refuses.
#include <cstddef>
#include <cstdint>
#include <string>

namespace wb::encoder {

class SerialPort {
 public:
  SerialPort() = default;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort() { close(); }

  [[nodiscard]] bool open(const std::string& device, int baud, std::string& error);
  void close() noexcept;
  bool isOpen() const noexcept { return fd_ >= 0; }
  /// All `n` bytes, or false.
  bool write(const std::uint8_t* data, std::size_t n) noexcept;
  /// Up to `cap` bytes within `timeoutNs`: the count, 0 on timeout, -1 on an error.
  long read(std::uint8_t* buf, std::size_t cap, std::int64_t timeoutNs) noexcept;
  int fd() const noexcept { return fd_; }
  const std::string& device() const noexcept { return device_; }
  int baud() const noexcept { return baud_; }

 private:
  int fd_ = -1;
  std::string device_;
  int baud_ = 0;
};

}  // namespace wb::encoder
