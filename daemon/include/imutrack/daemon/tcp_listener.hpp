// A TCP socket bound to where a ListenAddress says, for the stream server and the web view alike:
// the first of the host's addresses that binds, non-blocking and close-on-exec, with
// SO_REUSEADDR alone (with SO_REUSEPORT a second daemon on the port would share it silently
// instead of being told it is taken). Not yet listening: the caller says with what backlog.
#pragma once

#include "imutrack/daemon/listen_address.hpp"

namespace imutrack::daemon {

/// The bound socket, or -1 with errno set by the last bind that failed. Throws
/// std::invalid_argument ("cannot resolve \"HOST\": ...") for a host that does not resolve.
int bind_tcp(const ListenAddress& where);

/// The port a bound socket has (the one the kernel picked, for port 0).
int bound_port(int fd);

}  // namespace imutrack::daemon
