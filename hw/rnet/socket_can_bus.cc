#include "hw/rnet/socket_can_bus.h"

#include <cerrno>
#include <cstring>
#include <utility>

#if defined(__linux__)
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>
#endif

namespace autochair::hw::rnet {
namespace {

constexpr std::size_t kMaxInterfaceNameChars = 15;  // IFNAMSIZ - 1

std::string Describe(const std::string& interface_name, const char* what, int error) {
  return interface_name + ": " + what + ": " + std::strerror(error);
}

}  // namespace

bool IsValidInterfaceName(const std::string& name) {
  if (name.empty() || name.size() > kMaxInterfaceNameChars) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

CanBusOpener SocketCanOpener(std::string interface_name) {
  return [name = std::move(interface_name)]() -> nav::Result<std::unique_ptr<CanBus>> {
    nav::Result<std::unique_ptr<SocketCanBus>> bus = SocketCanBus::Open(name);
    if (!bus.ok()) return bus.status();
    return std::unique_ptr<CanBus>(std::move(bus).value());
  };
}

nav::Status SocketCanBus::IoError(const char* operation, int error) const {
  std::string message = Describe(interface_, operation, error);
  if (error == ENETDOWN) {
    message += " (bring it up: ip link set " + interface_ + " up type can bitrate 125000)";
  }
  return nav::Status::Error("can_io_error", message);
}

#if defined(__linux__)

nav::Result<std::unique_ptr<SocketCanBus>> SocketCanBus::Open(const std::string& interface_name) {
  if (!IsValidInterfaceName(interface_name)) {
    return nav::Status::Error("invalid_config",
                              "\"" + interface_name + "\": not a network interface name");
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int error = errno;
    std::string message = Describe(interface_name, "cannot open a CAN socket", error);
    if (error == EAFNOSUPPORT || error == EPROTONOSUPPORT) {
      message += " (load the can and can_raw kernel modules: modprobe can_raw)";
    }
    return nav::Status::Error("can_open_failed", message);
  }
  std::unique_ptr<SocketCanBus> bus(new SocketCanBus(fd, interface_name));
  const unsigned index = ::if_nametoindex(interface_name.c_str());
  if (index == 0) {
    return nav::Status::Error("can_open_failed",
                              Describe(interface_name, "no such CAN interface", errno));
  }
  // Every error class: bus-off, missing acknowledgements and the rest become CanErrorReports.
  const can_err_mask_t errors = CAN_ERR_MASK;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors) != 0) {
    return nav::Status::Error("can_open_failed",
                              Describe(interface_name, "cannot subscribe to error frames", errno));
  }
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(index);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    // ENODEV here: the interface exists but is not a CAN interface (eth0, a typo'd name).
    return nav::Status::Error("can_open_failed",
                              Describe(interface_name, "cannot bind a CAN socket", errno));
  }
  return bus;
}

SocketCanBus::~SocketCanBus() {
  if (fd_ >= 0) ::close(fd_);
}

nav::Result<CanWrite> SocketCanBus::Send(const CanFrame& frame) {
  can_frame raw{};
  raw.can_id =
      frame.extended ? ((frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (frame.id & CAN_SFF_MASK);
  if (frame.remote) raw.can_id |= CAN_RTR_FLAG;
  raw.can_dlc = frame.dlc > CAN_MAX_DLEN ? CAN_MAX_DLEN : frame.dlc;
  std::memcpy(raw.data, frame.data.data(), raw.can_dlc);
  for (;;) {
    const ssize_t n = ::write(fd_, &raw, sizeof raw);
    if (n == static_cast<ssize_t>(sizeof raw)) return CanWrite::kQueued;
    if (n >= 0) return IoError("write", EIO);  // a raw CAN socket writes whole frames or none
    if (errno == EINTR) continue;
    // The qdisc's queue (txqueuelen, 10 frames by default) or the socket buffer is full: the
    // bus is flooded or nobody takes our frames. Dropped, never queued for later.
    if (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK) return CanWrite::kBusy;
    return IoError("write", errno);
  }
}

nav::Result<std::optional<CanReceived>> SocketCanBus::Receive() {
  can_frame raw{};
  for (;;) {
    const ssize_t n = ::read(fd_, &raw, sizeof raw);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return std::optional<CanReceived>();
    if (n < 0) return IoError("read", errno);
    if (n != static_cast<ssize_t>(sizeof raw)) return IoError("read", EIO);
    break;
  }
  if (raw.can_id & CAN_ERR_FLAG) {
    const canid_t cls = raw.can_id & CAN_ERR_MASK;
    std::uint32_t bits = 0;
    if (cls & CAN_ERR_TX_TIMEOUT) bits |= kCanErrorTxTimeout;
    if (cls & CAN_ERR_LOSTARB) bits |= kCanErrorLostArbitration;
    if (cls & CAN_ERR_CRTL) {
      const std::uint8_t c = raw.data[1];
      if (c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) bits |= kCanErrorOverflow;
      if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) bits |= kCanErrorWarning;
      if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) bits |= kCanErrorPassive;
      if (c & CAN_ERR_CRTL_ACTIVE) bits |= kCanErrorActive;
    }
    if (cls & CAN_ERR_PROT) bits |= kCanErrorProtocol;
    if (cls & CAN_ERR_TRX) bits |= kCanErrorTransceiver;
    if (cls & CAN_ERR_ACK) bits |= kCanErrorNoAck;
    if (cls & CAN_ERR_BUSOFF) bits |= kCanErrorBusOff;
    if (cls & CAN_ERR_BUSERROR) bits |= kCanErrorBusError;
    if (cls & CAN_ERR_RESTARTED) bits |= kCanErrorRestarted;
    return std::optional<CanReceived>(CanErrorReport{bits});
  }
  CanFrame frame;
  frame.extended = (raw.can_id & CAN_EFF_FLAG) != 0;
  frame.remote = (raw.can_id & CAN_RTR_FLAG) != 0;
  frame.id = raw.can_id & (frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  frame.dlc = raw.can_dlc > CAN_MAX_DLEN ? CAN_MAX_DLEN : raw.can_dlc;
  std::memcpy(frame.data.data(), raw.data, frame.dlc);
  return std::optional<CanReceived>(frame);
}

#else  // !__linux__: SocketCAN does not exist; the drive reports the reason as a link error.

nav::Result<std::unique_ptr<SocketCanBus>> SocketCanBus::Open(const std::string& interface_name) {
  return nav::Status::Error("can_open_failed", interface_name + ": SocketCAN needs Linux");
}

SocketCanBus::~SocketCanBus() = default;

nav::Result<CanWrite> SocketCanBus::Send(const CanFrame&) { return IoError("write", ENOTSUP); }

nav::Result<std::optional<CanReceived>> SocketCanBus::Receive() { return IoError("read", ENOTSUP); }

#endif

}  // namespace autochair::hw::rnet
