#include "robot/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace botlab {

namespace {
speed_t speed_of(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 576000: return B576000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    default: return B0;
  }
}
}  // namespace

bool SerialPort::baud_supported(int baud) { return speed_of(baud) != B0; }

bool SerialPort::open(const std::string& path, int baud, std::string* error) {
  close();
  const speed_t speed = speed_of(baud);
  if (speed == B0) {
    if (error) *error = "baud rate " + std::to_string(baud) + " is not supported";
    return false;
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    if (error) *error = path + ": " + std::strerror(errno);
    return false;
  }
  // One program per port: a second driver on the same lidar would steal half of every revolution.
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (error) *error = path + ": busy (another program holds its lock)";
    ::close(fd);
    return false;
  }
  termios t{};
  if (::tcgetattr(fd, &t) != 0) {
    if (error) *error = path + ": not a serial port (" + std::strerror(errno) + ")";
    ::close(fd);
    return false;
  }
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, speed);
  ::cfsetospeed(&t, speed);
  if (::tcsetattr(fd, TCSANOW, &t) != 0) {
    if (error) *error = path + ": cannot configure (" + std::strerror(errno) + ")";
    ::close(fd);
    return false;
  }
  fd_ = fd;
  return true;
}

void SerialPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SerialPort::write_all(const std::vector<uint8_t>& bytes) {
  std::size_t done = 0;
  while (fd_ >= 0 && done < bytes.size()) {
    const ssize_t w = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
    } else if (w < 0 && (errno == EAGAIN || errno == EINTR)) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 100) < 0 && errno != EINTR) return false;
      if (p.revents & (POLLHUP | POLLERR)) return false;
    } else {
      return false;
    }
  }
  return fd_ >= 0;
}

long SerialPort::read_some(uint8_t* buf, std::size_t cap, int timeout_ms) {
  if (fd_ < 0) return -1;
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r < 0) return errno == EINTR ? 0 : -1;
  if (r == 0) return 0;
  const ssize_t n = ::read(fd_, buf, cap);
  if (n > 0) return static_cast<long>(n);
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
  // Raw mode with VMIN = VTIME = 0 reads 0 bytes when there are none: gone only on a hang-up.
  if (n == 0 && !(p.revents & (POLLHUP | POLLERR | POLLNVAL))) return 0;
  return -1;  // hang-up (the device went away) or a read error (EIO)
}

void SerialPort::flush_input() {
  if (fd_ >= 0) ::tcflush(fd_, TCIFLUSH);
}

bool SerialPort::set_dtr(bool on) {
  if (fd_ < 0) return false;
  int bits = TIOCM_DTR;
  return ::ioctl(fd_, on ? TIOCMBIS : TIOCMBIC, &bits) == 0;
}

}  // namespace botlab
