# Robotics logs: ROS 1 bags (format 2.0) and MCAP files read as topics of messages, their
# sensor_msgs/Imu and MagneticField topics as samples. Compressed chunks (zstd, lz4 with its
# frames' XXH32 checksums, bz2) with IMUTRACK_BAG_COMPRESSION; without it, stored chunks only.
imutrack_library(bags
  $<IF:$<BOOL:${IMUTRACK_BAG_COMPRESSION}>,src/chunk_decompression.cpp,src/chunk_decompression_absent.cpp>
  $<IF:$<BOOL:${IMUTRACK_BAG_COMPRESSION}>,src/chunk_compression.cpp,src/chunk_compression_absent.cpp>
  src/mcap_writer.cpp
  src/ros2_messages.cpp
  src/mcap_estimate_writer.cpp
  src/mapped_file.cpp
  src/mcap_records.cpp
  src/mcap_reader.cpp
  src/mcap_topic_log.cpp
  src/ros1_bag_topic_log.cpp
  src/topic_log.cpp
  src/imu_messages.cpp
  src/topic_statistics.cpp
  src/topic_clock.cpp
  src/topic_sample_source.cpp
  src/log_index.cpp
  src/log_samples.cpp
  src/message_truth_source.cpp)
pkg_check_modules(libdeflate REQUIRED IMPORTED_TARGET libdeflate)  # MCAP's CRC-32
target_link_libraries(imutrack_bags PUBLIC imutrack::tracker imutrack::logs
                                    PRIVATE PkgConfig::libdeflate)
if(IMUTRACK_BAG_COMPRESSION)
  pkg_check_modules(libzstd REQUIRED IMPORTED_TARGET libzstd)
  pkg_check_modules(liblz4 REQUIRED IMPORTED_TARGET liblz4)
  pkg_check_modules(libxxhash REQUIRED IMPORTED_TARGET libxxhash)  # lz4 frames' checksums
  find_package(BZip2 REQUIRED)
  target_link_libraries(imutrack_bags PRIVATE PkgConfig::libzstd PkgConfig::liblz4
                                              PkgConfig::libxxhash BZip2::BZip2)
endif()
