// SPDX-License-Identifier: Apache-2.0
#pragma once
// A small IPv4 UDP socket (POSIX). Opening resolves and binds and reports errors as text;
// sendTo/receiveFrom never throw or allocate.
#include <cstddef>
#include <cstdint>
#include <string>

namespace wb::link {

struct UdpAddress {
  std::uint32_t ip = 0;  ///< host byte order
  std::uint16_t port = 0;
  bool operator==(const UdpAddress& o) const { return ip == o.ip && port == o.port; }
  bool operator!=(const UdpAddress& o) const { return !(*this == o); }
  std::string toString() const;
};

/// "HOST:PORT" or "HOST" (default port); false with `error` on a malformed or unknown host.
[[nodiscard]] bool parseUdpAddress(const std::string& text, std::uint16_t defaultPort, UdpAddress& out, std::string& error);

class UdpSocket {
 public:
  UdpSocket() = default;
  ~UdpSocket() { close(); }
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// Bind to local (port 0: any free port). False with `error` set.
  [[nodiscard]] bool open(const UdpAddress& local, std::string& error);
  void close() noexcept;
  bool isOpen() const { return fd_ >= 0; }
  UdpAddress localAddress() const;

  /// True when the whole datagram was handed to the kernel.
  bool sendTo(const UdpAddress& to, const std::uint8_t* data, std::size_t len) noexcept;
  /// Wait up to timeoutNs (0: poll) for a datagram. Returns its length (truncated datagrams
  /// report their full length, larger than `cap`), 0 on timeout, -1 on error, -2 for an
  /// empty datagram.
  long receiveFrom(std::uint8_t* buf, std::size_t cap, UdpAddress& from, std::int64_t timeoutNs) noexcept;

 private:
  int fd_ = -1;
};

}  // namespace wb::link
