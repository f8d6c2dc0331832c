// SPDX-License-Identifier: Apache-2.0
#include "link/UdpSocket.hpp"

#include <arpa/inet.h>
#include <cerrno>
#include <cstring>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

namespace wb::link {

std::string UdpAddress::toString() const {
  return std::to_string((ip >> 24) & 255) + "." + std::to_string((ip >> 16) & 255) + "." + std::to_string((ip >> 8) & 255) + "." +
         std::to_string(ip & 255) + ":" + std::to_string(port);
}

bool parseUdpAddress(const std::string& text, std::uint16_t defaultPort, UdpAddress& out, std::string& error) {
  std::string host = text;
  long port = defaultPort;
  const auto colon = text.rfind(':');
  if (colon != std::string::npos) {
    host = text.substr(0, colon);
    const std::string p = text.substr(colon + 1);
    char* end = nullptr;
    port = std::strtol(p.c_str(), &end, 10);
    if (p.empty() || *end != '\0' || port < 0 || port > 65535) {
      error = "bad port '" + p + "' in '" + text + "' (0..65535)";
      return false;
    }
  }
  if (host.empty()) {
    error = "no host in '" + text + "'";
    return false;
  }
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &res) != 0 || res == nullptr) {
    error = "unknown host '" + host + "'";
    return false;
  }
  out.ip = ntohl(reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr.s_addr);
  out.port = static_cast<std::uint16_t>(port);
  freeaddrinfo(res);
  return true;
}

namespace {
sockaddr_in toSockaddr(const UdpAddress& a) {
  sockaddr_in s{};
  s.sin_family = AF_INET;
  s.sin_addr.s_addr = htonl(a.ip);
  s.sin_port = htons(a.port);
  return s;
}
}  // namespace

bool UdpSocket::open(const UdpAddress& local, std::string& error) {
  close();
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) {
    error = std::string("cannot create a UDP socket: ") + std::strerror(errno);
    return false;
  }
  const sockaddr_in s = toSockaddr(local);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&s), sizeof s) != 0) {
    error = "cannot bind UDP " + local.toString() + ": " + std::strerror(errno);
    close();
    return false;
  }
  return true;
}

void UdpSocket::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

UdpAddress UdpSocket::localAddress() const {
  sockaddr_in s{};
  socklen_t len = sizeof s;
  UdpAddress a;
  if (fd_ >= 0 && ::getsockname(fd_, reinterpret_cast<sockaddr*>(&s), &len) == 0) {
    a.ip = ntohl(s.sin_addr.s_addr);
    a.port = ntohs(s.sin_port);
  }
  return a;
}

bool UdpSocket::sendTo(const UdpAddress& to, const std::uint8_t* data, std::size_t len) noexcept {
  if (fd_ < 0) return false;
  const sockaddr_in s = toSockaddr(to);
  const ssize_t n = ::sendto(fd_, data, len, MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&s), sizeof s);
  return n == static_cast<ssize_t>(len);
}

long UdpSocket::receiveFrom(std::uint8_t* buf, std::size_t cap, UdpAddress& from, std::int64_t timeoutNs) noexcept {
  if (fd_ < 0) return -1;
  pollfd p{fd_, POLLIN, 0};
  timespec ts{};
  if (timeoutNs > 0) {
    ts.tv_sec = static_cast<time_t>(timeoutNs / 1000000000LL);
    ts.tv_nsec = static_cast<long>(timeoutNs % 1000000000LL);
  }
  const int r = ::ppoll(&p, 1, &ts, nullptr);
  if (r < 0) return errno == EINTR ? 0 : -1;
  if (r == 0) return 0;
  sockaddr_in s{};
  socklen_t len = sizeof s;
  const ssize_t n = ::recvfrom(fd_, buf, cap, MSG_TRUNC, reinterpret_cast<sockaddr*>(&s), &len);
  if (n < 0) return (errno == EAGAIN || errno == EWOULDBLOCK) ? 0 : -1;
  from.ip = ntohl(s.sin_addr.s_addr);
  from.port = ntohs(s.sin_port);
  // A zero-length datagram is still a datagram; report it as length 0 with a marker port.
  return n == 0 ? -2 : static_cast<long>(n);
}

}  // namespace wb::link
