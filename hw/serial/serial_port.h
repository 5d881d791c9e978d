#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>

#include "nav/core/status.h"

namespace autochair::hw::serial {

// Line speeds the port accepts (termios has no arbitrary rates).
bool IsSupportedBaud(int baud);

// A serial device in raw mode (8N1, no flow control, no echo, no line discipline), opened
// non-blocking so no call ever waits: the tick thread must not stall on a wedged adapter.
// Every error names the device. Move-only; closes on destruction.
class SerialPort {
 public:
  // Opens `device` (O_RDWR | O_NOCTTY | O_NONBLOCK), takes exclusive use of it, sets raw mode at
  // `baud` and discards whatever was queued before. Errors: "serial_open_failed" (missing,
  // busy, permission), "serial_config_failed" (not a tty, speed refused), "invalid_config".
  static nav::Result<SerialPort> Open(const std::string& device, int baud);

  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort();

  // Reads what is already there; 0 bytes when nothing is. A hang-up (the adapter or the far end
  // went away) or an I/O error is a "serial_io_error".
  nav::Result<std::size_t> Read(std::span<std::uint8_t> buffer);
  // Writes what the kernel accepts now: fewer bytes than given, maybe 0, when its buffer is full.
  nav::Result<std::size_t> Write(std::span<const std::uint8_t> bytes);

  bool is_open() const { return fd_ >= 0; }
  void Close();
  const std::string& device() const { return device_; }

 private:
  SerialPort(int fd, std::string device) : fd_(fd), device_(std::move(device)) {}
  nav::Status IoError(const char* operation, int error) const;

  int fd_ = -1;
  std::string device_;
};

}  // namespace autochair::hw::serial
