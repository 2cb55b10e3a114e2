// `imutrack replay --svg FILE`: a picture of the run, written without a plotting library.
//   with --truth   the error against time (total, heading, inclination, degrees), the score in
//                  the title;
//   without        roll, pitch and yaw (degrees, Z-Y-X) above the gyro bias in use (mrad/s).
// Both shade the time where the drift correction was at rest, rejected the accelerometer or
// rejected the magnetometer (the estimate's flags), so a user sees why the error grew where it
// did.
//
// A log of any length fits: the rows go into at most 2·kMaxBuckets time buckets, each keeping the
// least and greatest value of every series and the flags seen; when full, neighbours merge, so
// memory stays fixed and no spike is lost (each bucket's range is drawn).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace imutrack {

class ReplayPlot {
 public:
  enum class Kind {
    error,     ///< values: total, heading, inclination error, degrees
    attitude,  ///< values: roll, pitch, yaw, degrees; bias x, y, z, mrad/s
  };
  static constexpr std::size_t kMaxBuckets = 1024;

  explicit ReplayPlot(Kind kind) : kind_(kind) {}

  /// One row at t_s (increasing), its values as Kind says (error: the first three), and the
  /// estimate's StatusFlag bits.
  void add(double t_s, const std::array<double, 6>& values, std::uint32_t status);

  /// The SVG document, with title above the plot (escaped here; a newline starts a second line).
  std::string svg(const std::string& title) const;

  std::size_t rows() const { return rows_; }

 private:
  struct Bucket {
    double t0_s = 0, t1_s = 0;
    std::array<double, 6> lo{}, hi{};
    std::uint32_t status = 0;  ///< every flag seen in the bucket
  };
  void merge_pairs();

  Kind kind_;
  std::vector<Bucket> buckets_;
  std::size_t rows_per_bucket_ = 1;
  std::size_t rows_in_last_ = 0;
  std::size_t rows_ = 0;
};

}  // namespace imutrack
