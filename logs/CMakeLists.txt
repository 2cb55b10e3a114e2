# File formats: sample logs (plain or gzip), orientation and truth logs, segments, query times, CSV
# tables with file:line diagnostics, the number parser and printer, outputs that are replaced only
# when complete, and IoError, the one exception type of every I/O boundary.
imutrack_library(logs
  src/io_error.cpp
  src/line_source.cpp
  src/csv_numbers.cpp
  src/csv_table_reader.cpp
  src/column_layout.cpp
  src/sample_log_reader.cpp
  src/sample_log_writer.cpp
  src/truth_log_reader.cpp
  src/movement_segments.cpp
  src/query_times_reader.cpp
  src/output_file.cpp
  src/output_paths.cpp
  src/option_error.cpp
  src/csv_file_writer.cpp
  src/orientation_writer.cpp
  src/truth_writer.cpp
  src/utc_time.cpp
  src/regular_clock_fit.cpp
  src/retimed_sample_source.cpp)
target_link_libraries(imutrack_logs PUBLIC imutrack::tracker PRIVATE ZLIB::ZLIB)
