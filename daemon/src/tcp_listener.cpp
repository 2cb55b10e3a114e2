#include "imutrack/daemon/tcp_listener.hpp"

#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <string>

namespace imutrack::daemon {

int bind_tcp(const ListenAddress& where) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const int resolved = ::getaddrinfo(where.host.c_str(), where.port.c_str(), &hints, &found);
  if (resolved != 0) {
    throw std::invalid_argument("cannot resolve \"" + where.host +
                                "\": " + ::gai_strerror(resolved));
  }
  int bound = -1, bind_errno = 0;
  for (const addrinfo* a = found; a && bound < 0; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0) continue;
    const int one = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (::bind(fd, a->ai_addr, a->ai_addrlen) == 0) {
      bound = fd;
    } else {
      bind_errno = errno;
      ::close(fd);
    }
  }
  ::freeaddrinfo(found);
  if (bound < 0) errno = bind_errno;
  return bound;
}

int bound_port(int fd) {
  sockaddr_storage got{};
  socklen_t length = sizeof got;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&got), &length);
  return ntohs(got.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6*>(&got)->sin6_port
                                         : reinterpret_cast<sockaddr_in*>(&got)->sin_port);
}

}  // namespace imutrack::daemon
