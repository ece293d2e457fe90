// A serial port as a byte source: raw 8N1, no flow control, at the URI's rate (termios).
#include "slipguard/io/byte_source.h"

#include <cerrno>
#include <cstring>
#include <map>

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

namespace slipguard::io {

std::unique_ptr<ByteSource> openSerialSource(const StreamUri& uri) {
  static const std::map<int, speed_t> speeds{
      {1200, B1200},     {2400, B2400},     {4800, B4800},     {9600, B9600},     {19200, B19200},
      {38400, B38400},   {57600, B57600},   {115200, B115200}, {230400, B230400}, {460800, B460800},
      {921600, B921600}, {1000000, B1000000}, {2000000, B2000000}, {3000000, B3000000}, {4000000, B4000000}};
  const auto speed = speeds.find(uri.baud);
  if (speed == speeds.end()) throw StreamError("unsupported baud rate " + std::to_string(uri.baud), uri.text, true);
  const int fd = ::open(uri.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  // A device that is not there (yet: a USB receiver being plugged in) may come: not fatal.
  if (fd < 0) throw StreamError(std::string("cannot open serial port: ") + std::strerror(errno), uri.text, errno == EACCES);
  termios t{};
  if (::tcgetattr(fd, &t) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw StreamError("not a serial port (" + why + ")", uri.text, true);
  }
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, speed->second);
  ::cfsetospeed(&t, speed->second);
  if (::tcsetattr(fd, TCSANOW, &t) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw StreamError("cannot set the serial port to " + std::to_string(uri.baud) + " 8N1 raw (" + why + ")", uri.text, true);
  }
  return std::make_unique<FdByteSource>(fd);
}

}  // namespace slipguard::io
