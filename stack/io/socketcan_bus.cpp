#include "stack/io/socketcan_bus.h"

#include <linux/can/raw.h>
#include <linux/sockios.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace copilot::bus {
namespace {

std::string errno_text(int e) { return std::strerror(e); }

}  // namespace

bool socketcan_supported(std::string* why) {
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    if (why) *why = "socket(PF_CAN, SOCK_RAW, CAN_RAW) failed: " + errno_text(errno) + " (this kernel has no CAN support)";
    return false;
  }
  ::close(fd);
  return true;
}

SocketCanBus::SocketCanBus(const std::string& interface) : interface_(interface) {
  const auto fail = [&](const std::string& what, int e) {
    const std::string msg = "socketcan://" + interface_ + ": " + what + ": " + errno_text(e);
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(msg);
  };
  if (interface_.empty() || interface_.size() >= IFNAMSIZ) {
    throw std::runtime_error("socketcan://" + interface_ + ": not a valid interface name");
  }
  fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd_ < 0) {
    const int e = errno;
    fail(e == EAFNOSUPPORT ? "this kernel has no CAN support (socket(PF_CAN) failed)" : "cannot open a CAN socket",
         e);
  }
  const unsigned index = ::if_nametoindex(interface_.c_str());
  if (index == 0) fail("no such interface", errno);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) fail("cannot bind", errno);
}

SocketCanBus::~SocketCanBus() {
  if (fd_ >= 0) ::close(fd_);
}

bool SocketCanBus::send(const can_frame& frame) {
  const ssize_t n = ::write(fd_, &frame, sizeof frame);
  return n == static_cast<ssize_t>(sizeof frame);
}

std::optional<TimedFrame> SocketCanBus::receive(double timeout_s) {
  pollfd p{fd_, POLLIN, 0};
  const int ms = timeout_s <= 0.0 ? 0 : static_cast<int>(std::ceil(timeout_s * 1000.0));
  if (::poll(&p, 1, ms) <= 0 || !(p.revents & POLLIN)) return std::nullopt;
  TimedFrame out;
  if (::read(fd_, &out.frame, sizeof out.frame) != static_cast<ssize_t>(sizeof out.frame)) return std::nullopt;
  timeval tv{};
  if (::ioctl(fd_, SIOCGSTAMP, &tv) == 0) {
    out.t_s = static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec);
  } else {
    out.t_s = now_s();
  }
  return out;
}

double SocketCanBus::now_s() const {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace copilot::bus
