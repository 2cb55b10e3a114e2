# Devices: their protocols (one FrameDecoder per protocol, with the encoders the emulator and the
# tests use), the serial transport (ports, raw captures, the emulator) and the time of samples from
# devices without a clock.
imutrack_library(drivers
  src/protocols/xsens_mtdata2.cpp
  src/protocols/mip.cpp
  src/protocols/vectornav.cpp
  src/protocols/witmotion.cpp
  src/protocols/ascii_lines.cpp
  src/protocols/decoder_registry.cpp
  src/protocols/encoders.cpp
  src/protocols/protocol_guess.cpp
  src/serial/byte_source.cpp
  src/serial/serial_port.cpp
  src/serial/port_probe.cpp
  src/serial/raw_capture.cpp
  src/serial/emulated_imu.cpp
  src/timing/sample_clock.cpp
  src/timing/clockless_timing.cpp
  src/timing/two_sided_times.cpp
  src/timing/decoded_sample_source.cpp
  src/timing/device_timeline.cpp)
target_link_libraries(imutrack_drivers PUBLIC imutrack::tracker imutrack::logs
                      PRIVATE PkgConfig::libserialport)
