#include "stack/io/bridge.h"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace copilot::bus {
namespace {

constexpr std::uint32_t kTickMagic = 0x4B545043;   // "CPTK"
constexpr std::uint32_t kReplyMagic = 0x50525043;  // "CPRP"
constexpr std::uint32_t kMaxFrames = 100000;
constexpr std::uint32_t kMaxPixels = 4096u * 4096u;

// Appends raw bytes (resize + memcpy: GCC 12 misreports vector::insert of a few bytes, bug 107852).
void put_bytes(std::vector<std::uint8_t>& b, const void* p, std::size_t n) {
  const std::size_t at = b.size();
  b.resize(at + n);
  std::memcpy(b.data() + at, p, n);
}
template <class T>
void put(std::vector<std::uint8_t>& b, T v) {
  put_bytes(b, &v, sizeof v);
}

sockaddr_un address(const std::string& path) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof a.sun_path) {
    throw std::runtime_error("bridge://" + path + ": a socket path must be 1-" + std::to_string(sizeof a.sun_path - 1) + " characters");
  }
  std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
  return a;
}

}  // namespace

BridgeSocket BridgeSocket::serve(const std::string& path, double timeout_s) {
  const sockaddr_un a = address(path);
  const int s = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (s < 0) throw std::runtime_error("bridge://" + path + ": socket: " + std::strerror(errno));
  ::unlink(path.c_str());
  if (::bind(s, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 || ::listen(s, 1) != 0) {
    const std::string why = std::strerror(errno);
    ::close(s);
    throw std::runtime_error("bridge://" + path + ": cannot listen: " + why);
  }
  pollfd p{s, POLLIN, 0};
  const int ready = ::poll(&p, 1, static_cast<int>(timeout_s * 1000));
  if (ready <= 0) {
    ::close(s);
    ::unlink(path.c_str());
    throw std::runtime_error("bridge://" + path + ": no copilot connected within " + std::to_string(static_cast<int>(timeout_s)) + " s");
  }
  const int c = ::accept4(s, nullptr, nullptr, SOCK_CLOEXEC);
  ::close(s);
  if (c < 0) throw std::runtime_error("bridge://" + path + ": accept: " + std::strerror(errno));
  return BridgeSocket(c, path, true);
}

BridgeSocket BridgeSocket::connect(const std::string& path, double timeout_s) {
  const sockaddr_un a = address(path);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::string why;
  do {
    const int s = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (s < 0) throw std::runtime_error("bridge://" + path + ": socket: " + std::strerror(errno));
    if (::connect(s, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0) return BridgeSocket(s, path, false);
    why = std::strerror(errno);
    ::close(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  } while (std::chrono::steady_clock::now() < until);
  throw std::runtime_error("bridge://" + path + ": cannot connect (" + why + "); is copilot-sim run --bridge " + path + " running?");
}

BridgeSocket::BridgeSocket(BridgeSocket&& o) noexcept : fd_(o.fd_), path_(std::move(o.path_)), owner_(o.owner_) {
  o.fd_ = -1;
  o.owner_ = false;
}

BridgeSocket::~BridgeSocket() {
  if (fd_ >= 0) ::close(fd_);
  if (owner_) ::unlink(path_.c_str());
}

void BridgeSocket::write_all(const std::vector<std::uint8_t>& bytes) {
  std::size_t off = 0;
  while (off < bytes.size()) {
    const ssize_t n = ::send(fd_, bytes.data() + off, bytes.size() - off, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("bridge://" + path_ + ": the peer went away (" + std::strerror(errno) + ")");
    off += static_cast<std::size_t>(n);
  }
}

bool BridgeSocket::read_all(void* dst, std::size_t n, bool eof_ok) {
  auto* p = static_cast<std::uint8_t*>(dst);
  std::size_t off = 0;
  while (off < n) {
    const ssize_t r = ::recv(fd_, p + off, n - off, 0);
    if (r < 0 && errno == EINTR) continue;
    if (r == 0 && off == 0 && eof_ok) return false;
    if (r <= 0) throw std::runtime_error("bridge://" + path_ + ": the peer closed the socket mid-message");
    off += static_cast<std::size_t>(r);
  }
  return true;
}

void BridgeSocket::send(const BridgeTick& t) {
  buf_.clear();
  put(buf_, kTickMagic);
  put(buf_, t.t_s);
  put(buf_, static_cast<std::uint8_t>(t.done));
  put(buf_, static_cast<std::uint32_t>(t.rx.size()));
  for (const auto& f : t.rx) {
    put(buf_, f.frame.can_id);
    put(buf_, f.frame.len);
    put_bytes(buf_, f.frame.data, 8);
    put(buf_, f.t_s);
  }
  put(buf_, static_cast<std::uint32_t>(t.depth.size()));
  for (const auto& [k, img] : t.depth) {
    put(buf_, k);
    put(buf_, static_cast<std::uint32_t>(img.width));
    put(buf_, static_cast<std::uint32_t>(img.height));
    put(buf_, img.stamp_s);
    put_bytes(buf_, img.mm.data(), img.mm.size() * 2);
  }
  write_all(buf_);
}

bool BridgeSocket::receive(BridgeTick& t) {
  std::uint32_t magic = 0;
  if (!read_all(&magic, 4, true)) return false;
  if (magic != kTickMagic) throw std::runtime_error("bridge://" + path_ + ": not a tick message (bad magic)");
  std::uint8_t done = 0;
  std::uint32_t n = 0;
  read_all(&t.t_s, 8, false);
  read_all(&done, 1, false);
  t.done = done != 0;
  read_all(&n, 4, false);
  if (n > kMaxFrames) throw std::runtime_error("bridge://" + path_ + ": tick with " + std::to_string(n) + " CAN frames");
  t.rx.resize(n);
  for (auto& f : t.rx) {
    f.frame = {};
    read_all(&f.frame.can_id, 4, false);
    read_all(&f.frame.len, 1, false);
    read_all(f.frame.data, 8, false);
    read_all(&f.t_s, 8, false);
    if (f.frame.len > 8) throw std::runtime_error("bridge://" + path_ + ": CAN frame with length " + std::to_string(f.frame.len));
  }
  read_all(&n, 4, false);
  if (n > 16) throw std::runtime_error("bridge://" + path_ + ": tick with " + std::to_string(n) + " depth frames");
  t.depth.resize(n);
  for (auto& [k, img] : t.depth) {
    std::uint32_t w = 0, h = 0;
    read_all(&k, 4, false);
    read_all(&w, 4, false);
    read_all(&h, 4, false);
    read_all(&img.stamp_s, 8, false);
    if (static_cast<std::uint64_t>(w) * h > kMaxPixels) throw std::runtime_error("bridge://" + path_ + ": depth frame too large");
    img.width = static_cast<int>(w);
    img.height = static_cast<int>(h);
    img.mm.resize(static_cast<std::size_t>(w) * h);
    read_all(img.mm.data(), img.mm.size() * 2, false);
  }
  return true;
}

void BridgeSocket::send(const BridgeReply& r) {
  buf_.clear();
  put(buf_, kReplyMagic);
  put(buf_, static_cast<std::uint32_t>(r.tx.size()));
  for (const auto& f : r.tx) {
    put(buf_, f.can_id);
    put(buf_, f.len);
    put_bytes(buf_, f.data, 8);
  }
  const BridgeTelemetry& m = r.telemetry;
  put(buf_, m.state);
  put(buf_, m.reason);
  put(buf_, static_cast<std::uint8_t>(m.door_icon));
  put(buf_, static_cast<std::uint8_t>(m.has_path));
  put(buf_, m.door_x_odom_m);
  put(buf_, m.door_y_odom_m);
  put(buf_, m.door_width_m);
  put(buf_, m.frames_fused);
  write_all(buf_);
}

bool BridgeSocket::receive(BridgeReply& r) {
  std::uint32_t magic = 0, n = 0;
  if (!read_all(&magic, 4, true)) return false;
  if (magic != kReplyMagic) throw std::runtime_error("bridge://" + path_ + ": not a reply message (bad magic)");
  read_all(&n, 4, false);
  if (n > kMaxFrames) throw std::runtime_error("bridge://" + path_ + ": reply with " + std::to_string(n) + " CAN frames");
  r.tx.resize(n);
  for (auto& f : r.tx) {
    f = {};
    read_all(&f.can_id, 4, false);
    read_all(&f.len, 1, false);
    read_all(f.data, 8, false);
    if (f.len > 8) throw std::runtime_error("bridge://" + path_ + ": CAN frame with length " + std::to_string(f.len));
  }
  BridgeTelemetry& m = r.telemetry;
  std::uint8_t icon = 0, path = 0;
  read_all(&m.state, 1, false);
  read_all(&m.reason, 1, false);
  read_all(&icon, 1, false);
  read_all(&path, 1, false);
  m.door_icon = icon != 0;
  m.has_path = path != 0;
  read_all(&m.door_x_odom_m, 8, false);
  read_all(&m.door_y_odom_m, 8, false);
  read_all(&m.door_width_m, 8, false);
  read_all(&m.frames_fused, 8, false);
  return true;
}

}  // namespace copilot::bus
