// A client of the daemon's protocol: connect, ask for estimates at 10 Hz, print a few.
//   watch_daemon [ADDRESS]     (default 127.0.0.1:2948; also [::1]:PORT or unix:PATH)
#include <cstdio>
#include <exception>
#include <string>

#include "imutrack/daemon/protocol_client.hpp"

int main(int argc, char** argv) {
  const std::string address = argc > 1 ? argv[1] : "127.0.0.1:2948";
  try {
    imutrack::daemon::ProtocolClient client(address);
    client.send("?WATCH={\"enable\":true,\"rate\":10};\n");
    for (int shown = 0; shown < 10;) {
      const auto att = client.wait_for("ATT", 5.0);
      if (!att) {
        std::fprintf(stderr, "watch_daemon: no estimate from %s in 5 s\n", address.c_str());
        return 1;
      }
      std::printf("t %.3f s  roll %7.2f  pitch %7.2f  yaw %7.2f deg\n",
                  (*att)["time"].get<double>(), (*att)["roll"].get<double>(),
                  (*att)["pitch"].get<double>(), (*att)["yaw"].get<double>());
      ++shown;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "watch_daemon: %s\n", e.what());
    return 1;
  }
  return 0;
}
