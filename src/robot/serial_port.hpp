#pragma once
// A raw serial port (termios 8N1, no flow control) with the modem lines the RPLIDAR A1's USB adapter
// uses: DTR drives its motor. A thin adapter: open, write, read with a timeout, DTR.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace botlab {

// What the driver needs of a serial line (the driver's tests give it a scripted one).
class SerialLink {
 public:
  virtual ~SerialLink() = default;
  // Opens, locks (one program per port) and configures it; false with *error naming the path and why.
  virtual bool open(const std::string& path, int baud, std::string* error) = 0;
  virtual void close() = 0;
  // Writes every byte (waiting while the port is full); false when the device is gone.
  virtual bool write_all(const std::vector<uint8_t>& bytes) = 0;
  // Waits up to timeout_ms for bytes. Returns the count read, 0 on timeout or a signal, -1 when the
  // device is gone (hang-up, read error).
  virtual long read_some(uint8_t* buf, std::size_t cap, int timeout_ms) = 0;
  // Discards bytes received and not yet read.
  virtual void flush_input() = 0;
  // Sets (true) or clears the DTR line; false when the port has no modem lines (a pseudo-terminal).
  virtual bool set_dtr(bool on) = 0;
};

class SerialPort : public SerialLink {
 public:
  SerialPort() = default;
  ~SerialPort() override { close(); }
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  bool open(const std::string& path, int baud, std::string* error) override;
  void close() override;
  bool is_open() const { return fd_ >= 0; }
  bool write_all(const std::vector<uint8_t>& bytes) override;
  long read_some(uint8_t* buf, std::size_t cap, int timeout_ms) override;
  void flush_input() override;
  bool set_dtr(bool on) override;

  // The termios speed constant for a baud rate; false when the rate is not one termios knows.
  static bool baud_supported(int baud);

 private:
  int fd_ = -1;
};

}  // namespace botlab
