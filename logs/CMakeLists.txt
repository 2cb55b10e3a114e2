# File formats: sample logs (plain or gzip), orientation and truth logs, segments, query times, CSV
# tables with file:line diagnostics, the number parser and printer, outputs that are replaced only
# when complete, and IoError, the one exception type of every I/O boundary.
add_library(imutrack_logs
  src/io_error.cpp
  src/line_source.cpp
  src/csv_numbers.cpp
  src/csv_table_reader.cpp
  src/sample_log_reader.cpp
  src/sample_log_writer.cpp
  src/truth_log_reader.cpp
  src/movement_segments.cpp
  src/query_times_reader.cpp
  src/output_file.cpp
  src/output_paths.cpp
  src/csv_file_writer.cpp
  src/orientation_csv_writer.cpp
  src/utc_time.cpp)
add_library(imutrack::logs ALIAS imutrack_logs)
target_include_directories(imutrack_logs PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(imutrack_logs PROPERTIES EXPORT_NAME logs)
imutrack_set_warnings(imutrack_logs)
target_link_libraries(imutrack_logs PUBLIC imutrack::tracker PRIVATE ZLIB::ZLIB)
