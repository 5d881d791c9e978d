#include "hw/serial/serial_port.h"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>
#include <utility>

namespace autochair::hw::serial {
namespace {

std::optional<speed_t> SpeedOf(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    default:
      return std::nullopt;
  }
}

std::string Describe(const std::string& device, const char* what, int error) {
  return device + ": " + what + ": " + std::strerror(error);
}

// Raw 8N1 without flow control: the board never throttles us, so output cannot back up behind
// a stalled handshake line and deliver stale commands late.
nav::Status Configure(int fd, const std::string& device, speed_t speed) {
  termios tio{};
  if (tcgetattr(fd, &tio) != 0) {
    return nav::Status::Error("serial_config_failed", Describe(device, "tcgetattr", errno));
  }
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB);
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  // VMIN 1 with O_NONBLOCK: an empty port answers EAGAIN, so a read of 0 bytes can only mean
  // a hang-up. (VMIN 0 would return 0 for both.)
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  if (cfsetispeed(&tio, speed) != 0 || cfsetospeed(&tio, speed) != 0 ||
      tcsetattr(fd, TCSANOW, &tio) != 0) {
    return nav::Status::Error("serial_config_failed", Describe(device, "tcsetattr", errno));
  }
  // tcsetattr succeeds when any of the changes took: check the speed really did.
  termios applied{};
  if (tcgetattr(fd, &applied) != 0 || cfgetospeed(&applied) != speed) {
    return nav::Status::Error("serial_config_failed",
                              device + ": the driver refused the requested baud rate");
  }
  // Bytes queued before we owned the port belong to nobody.
  tcflush(fd, TCIOFLUSH);
  return nav::Status::Ok();
}

}  // namespace

bool IsSupportedBaud(int baud) { return SpeedOf(baud).has_value(); }

nav::Result<SerialPort> SerialPort::Open(const std::string& device, int baud) {
  const std::optional<speed_t> speed = SpeedOf(baud);
  if (!speed) {
    return nav::Status::Error("invalid_config",
                              device + ": unsupported baud rate " + std::to_string(baud));
  }
  const int fd = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    return nav::Status::Error("serial_open_failed",
                              Describe(device, "cannot open serial device", errno));
  }
  SerialPort port(fd, device);
  if (!isatty(fd)) {
    return nav::Status::Error("serial_config_failed",
                              Describe(device, "not a serial device", errno));
  }
  // Two processes writing commands to one board would interleave frames.
  if (ioctl(fd, TIOCEXCL) != 0) {
    return nav::Status::Error("serial_open_failed",
                              Describe(device, "cannot take exclusive use", errno));
  }
  if (nav::Status s = Configure(fd, device, *speed); !s.ok()) return s;
  return port;
}

SerialPort::SerialPort(SerialPort&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), device_(std::move(other.device_)) {}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    Close();
    fd_ = std::exchange(other.fd_, -1);
    device_ = std::move(other.device_);
  }
  return *this;
}

SerialPort::~SerialPort() { Close(); }

void SerialPort::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

nav::Status SerialPort::IoError(const char* operation, int error) const {
  return nav::Status::Error("serial_io_error", Describe(device_, operation, error));
}

nav::Result<std::size_t> SerialPort::Read(std::span<std::uint8_t> buffer) {
  if (fd_ < 0) return IoError("read", EBADF);
  for (;;) {
    const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
    if (n > 0) return static_cast<std::size_t>(n);
    // With O_NONBLOCK an empty tty answers EAGAIN; 0 is end of file, i.e. a hang-up.
    if (n == 0 && !buffer.empty()) {
      return nav::Status::Error("serial_io_error", device_ + ": read: device hung up");
    }
    if (n == 0) return std::size_t{0};
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return std::size_t{0};
    return IoError("read", errno);
  }
}

nav::Result<std::size_t> SerialPort::Write(std::span<const std::uint8_t> bytes) {
  if (fd_ < 0) return IoError("write", EBADF);
  for (;;) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n >= 0) return static_cast<std::size_t>(n);
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return std::size_t{0};
    return IoError("write", errno);
  }
}

}  // namespace autochair::hw::serial
