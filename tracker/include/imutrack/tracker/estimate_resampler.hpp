// Estimates at arbitrary times, from a stream of estimates at sample times.
//
// Between two consecutive estimates a and b the body turned along the geodesic from q_a to q_b (the
// rate of sample b was held over (t_a, t_b]), so the orientation at t_a ≤ t ≤ t_b is
// slerp_s(q_a, q_b) with s = (t − t_a)/(t_b − t_a) (eq. 2.11), and the rate is b's.
//
// Use it streaming: push() each estimate in time order, then answer every query time up to
// newest_t() with at(). Query times must not decrease. Holds two estimates; never allocates.
#pragma once

#include "imutrack/tracker/estimate.hpp"

namespace imutrack {

class EstimateResampler {
 public:
  /// Offers the next estimate; its time must be after the previous one's.
  void push(const Estimate& e);

  bool empty() const { return count_ == 0; }
  /// Time of the newest estimate pushed; queries up to it can be answered.
  double newest_t() const { return newest_.t_s; }

  /// The estimate at time t. t at a pushed estimate's time returns it unchanged; t between the two
  /// newest is interpolated (kStatusInterpolated); any other t gives q = NaN and kStatusOutOfRange.
  Estimate at(double t) const;

  /// The out-of-range answer for t (also used for queries after the last estimate).
  static Estimate out_of_range(double t);

 private:
  Estimate previous_;
  Estimate newest_;
  int count_ = 0;  ///< estimates pushed, saturating at 2
};

}  // namespace imutrack
