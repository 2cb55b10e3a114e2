# Everything that turns bytes from outside into samples and back: sample logs (plain or gzip) and,
# later, serial ports and device protocols.
add_library(imutrack_drivers
  src/io_error.cpp
  src/line_source.cpp
  src/csv_table_reader.cpp
  src/sample_log_reader.cpp
  src/sample_log_writer.cpp
  src/truth_log_reader.cpp
  src/movement_segments.cpp
  src/query_times_reader.cpp
  src/csv_numbers.cpp
  src/output_file.cpp
  src/csv_file_writer.cpp
  src/orientation_csv_writer.cpp
  src/xsens_mtdata2.cpp
  src/mip.cpp
  src/vectornav.cpp
  src/witmotion.cpp
  src/ascii_lines.cpp
  src/decoder_registry.cpp
  src/encoders.cpp
  src/byte_source.cpp
  src/serial_port.cpp
  src/raw_capture.cpp
  src/emulated_imu.cpp
  src/decoded_sample_source.cpp
  src/sample_clock.cpp
  src/clockless_timing.cpp
  src/protocol_guess.cpp)
add_library(imutrack::drivers ALIAS imutrack_drivers)
target_include_directories(imutrack_drivers PUBLIC include)
target_link_libraries(imutrack_drivers PUBLIC imutrack::tracker
                      PRIVATE ZLIB::ZLIB PkgConfig::libserialport imutrack_warnings)
