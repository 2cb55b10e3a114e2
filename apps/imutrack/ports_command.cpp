#include "ports_command.hpp"

#include <cstdio>

#include "imutrack/drivers/serial/serial_port.hpp"

namespace imutrack {

std::function<int()> add_ports_command(CLI::App& app) {
  app.add_subcommand("ports", "List serial ports: path, description, USB VID:PID, serial, maker");
  return []() {
    const auto ports = list_serial_ports();
    if (ports.empty()) std::printf("no serial ports found\n");
    for (const auto& p : ports) {
      std::printf("%s\t%s", p.path.c_str(), p.description.c_str());
      if (p.usb_vid) {
        std::printf("\tusb:%04x:%04x", *p.usb_vid, *p.usb_pid);
        if (!p.serial_number.empty()) std::printf(":%s", p.serial_number.c_str());
        if (!p.manufacturer.empty()) std::printf("\t%s", p.manufacturer.c_str());
      }
      std::printf("\n");
    }
    return 0;
  };
}

}  // namespace imutrack
