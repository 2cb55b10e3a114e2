#include "imutrack/tracker/status_names.hpp"

#include "imutrack/tracker/estimate.hpp"

namespace imutrack {

std::string status_names(std::uint32_t status) {
  static constexpr struct {
    std::uint32_t bit;
    const char* name;
  } kNames[] = {{kStatusFirstSample, "first_sample"},
                {kStatusGap, "gap"},
                {kStatusRejectedNonFinite, "rejected_non_finite"},
                {kStatusRejectedTime, "rejected_time"},
                {kStatusRenormalized, "renormalized"},
                {kStatusInterpolated, "interpolated"},
                {kStatusOutOfRange, "out_of_range"},
                {kStatusResumed, "resumed"},
                {kStatusAtRest, "at_rest"},
                {kStatusAccelRejected, "accel_rejected"},
                {kStatusMagRejected, "mag_rejected"},
                {kStatusMagReferenceReset, "mag_reference_reset"},
                {kStatusRejectedImplausible, "rejected_implausible"},
                {kStatusStateRestored, "state_restored"},
                {kStatusTimeRebased, "time_rebased"},
                {kStatusGyroSaturated, "gyro_saturated"},
                {kStatusHeadingUncertain, "heading_uncertain"}};
  std::string words;
  std::uint32_t known = 0;
  for (const auto& n : kNames) {
    known |= n.bit;
    if (status & n.bit) words += (words.empty() ? "" : ", ") + std::string(n.name);
  }
  if (status & ~known) words += (words.empty() ? "" : ", ") + std::string("unknown bits");
  return words.empty() ? "ok" : words;
}

}  // namespace imutrack
