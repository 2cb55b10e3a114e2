// Times for the samples of a device without a clock of its own (WitMotion, the ascii stream,
// VectorNav ASCII), reconstructed from the arrival times of the chunks that carried them and
// their order alone: never a chunk's raw arrival time (two samples in one chunk would share it),
// never an assumed rate.
//
// The model is the device's: sample k is taken at t_k = t_0 + k·T, and reaches the host at
// a_k = t_k + d_k, after a transport delay d_k ≥ 0 that USB-serial adapters make bursty (an FTDI
// chip holds bytes for its 16 ms latency timer or until a 62-byte packet is full). So:
// - the period T is the slope of arrival time over sample index: a least-squares fit over the
//   last tau_period_s, unbiased by delays that come and go, and following the crystal's drift;
// - a sample is never after the bytes that carried it, and the samples of one chunk were taken a
//   period apart, so sample j of n in a chunk that arrived at a is at most a − (n−1−j)·T;
// - between those bounds the estimate advances by T a sample, a little faster (creep), so that it
//   settles onto the lower envelope of the arrivals: the samples that came with the least delay.
//   This is the minimum-delay idea of Olson's passive synchronisation (IROS 2010). The envelope
//   is also remembered: the least of arrival − T·index over the last envelope_s, in blocks, is a
//   line the estimate is never above (rising by T plus its uncertainty, the creep beyond its
//   floor: from a block seconds back, a young period's error would put it below the samples,
//   2.8 ms early for WitMotion at 100 Hz timed by its bytes). An adapter's least delay comes
//   back only when the USB frames' phase to the samples does (every 1 ms / crystal error:
//   12.5 s at 80 ppm), so a creep alone would drift up to a frame late in between. The
//   estimate can also run early of the envelope (the fit is young, or the host was too busy to read
//   for a while): whenever every chunk of the last gap_window_s came late of it, it is raised by
//   the least of those latenesses, half a period a sample at most, so it meets the envelope from
//   both sides.
// - delays that change for good bias a fit over all arrivals: a host busy for the first
//   seconds (the reads held up by tens of ms) and then prompt makes the arrivals' slope too
//   flat for as long as the fit remembers, and the line with it. So the least-delayed chunks of
//   the envelope's blocks are fitted too, again through those within two USB frames of the line
//   under them (the blocks in which nothing was read promptly drop out), and when that slope
//   parts from the arrivals' by more than a frame across the memory, it is the period.
// - a frame lost on the way (the decoder skipped bytes: without that, no frame is lost) shows as
//   every later arrival coming a period later than the estimate: when the least lateness over
//   gap_window_s after the loss exceeds ~half a period, the missing periods are counted and
//   skipped, so the tracker sees a missing sample, not a long one. Lateness alone is no evidence:
//   an adapter's packets can beat with the sample period and arrive late for seconds. A chunk
//   later than any transport delay (max_delay_s) is watched the same way: a busy host may have
//   held the read up, and all its samples are then in it and in the next chunks (counting them
//   missing at once made a loaded host's times run ~100 ms off for good); only a pause makes
//   every later chunk late too. A pause longer than pause_s is skipped at once.
// - once the fit is mature, the period moves no faster than period_drift_per_s: stalls of
//   seconds that are taken for pauses make the index jump, and a fit free to follow would run
//   the estimate off, and the skips that brings would pull it further still.
// - a chunk may tell more than its arrival (ChunkBounds: ClocklessTiming's bounds from the bytes
//   around its samples): the last sample's bound, the first one's, and whether the last one's is
//   a delay like the others or only a bound (its frame waited for the next one's bytes). The
//   chunk is one point of the fit and the line: its first sample at its bound when that says
//   more, never a bound extrapolated with the period the points fit.
//
// Causal: a chunk's samples are timed when it arrives (only the very first chunk, if it holds
// several samples, waits for the second, which tells the period). No allocation, no throw.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

namespace imutrack {

struct SampleClockParams {
  /// Least fraction of a period by which the estimate runs ahead of the fitted period per
  /// sample, so it settles onto the least-delayed arrivals rather than drifting early. The creep
  /// used is larger while the fit is uncertain: three standard errors of the fitted period, up to
  /// 5% (the first second's fit can be a few per cent short; running late, the estimate meets the
  /// chunks' bounds, where running early only the raise below would lift it, half a second on).
  /// 2e-5 of a period is 20 µs a second: what a crystal's drift (ppm over minutes) needs.
  double creep = 2e-5;
  double tau_period_s = 20.0;  ///< memory of the period fit, s: long next to the delays' spread
  /// Fastest relative change of the period once the fit has tau_period_s of data, per second:
  /// a crystal's frequency drifts by ppm over minutes (0.5 ppm/s in a warm-up), so 5 ppm/s is
  /// ten times what a sensor does and far less than what a host's delays can pull a fit by.
  double period_drift_per_s = 5e-6;
  /// After bytes were lost, a lost frame is declared when every chunk over this long arrived
  /// more than gap_threshold periods after the estimate, s: long enough to hold least-delayed
  /// chunks.
  double gap_window_s = 0.5;
  double gap_threshold = 0.6;  ///< periods of lateness over the whole window that mean a loss
  /// A chunk whose first sample could not have been taken until this long after the estimate
  /// may be a read a busy host held up (its samples are all there) or a short pause of the
  /// sensor (they were never taken): it is watched as after lost bytes, and a pause is declared
  /// if every chunk of the next windows comes more than half this late, s. Longer than any
  /// transport delay (FTDI's latency timer: 16 ms).
  double max_delay_s = 0.1;
  /// A chunk this late is a pause at once, s: longer than a busy host holds a read up.
  double pause_s = 1.0;
  double settle_s = 2.0;  ///< no loss is declared before the period fit has this much data, s
  /// Memory of the least-delay line, s: longer than the beat of the adapter's 1 ms USB frames
  /// with a crystal 80 ppm off (12.5 s), short next to the minutes over which its drift moves
  /// the period. Used once the fit has envelope_after_s of data.
  double envelope_s = 20.0;
  double envelope_after_s = 1.0;
};

struct SampleClockCounters {
  std::uint64_t samples = 0;          ///< timed
  std::uint64_t missing_periods = 0;  ///< samples the device sent that never arrived
  std::uint64_t pauses = 0;           ///< gaps longer than pause_s
  /// Chunks whose first sample came later than any transport delay but within pause_s: the
  /// first read of a backlog after the host held its reader up (or a short pause of the sensor,
  /// which then also counts missing periods).
  std::uint64_t late_reads = 0;
};

/// What one chunk says of its samples' times, host clock, s.
struct ChunkBounds {
  /// The last sample was taken by then: the chunk's arrival, or earlier.
  double last_s = 0.0;
  /// The first sample was taken by then; +inf: nothing more than last_s tells.
  double first_s = std::numeric_limits<double>::infinity();
  /// last_s is as close to the sample as the transport allows (an arrival: its delay is one of
  /// the delays the least-delay line is made of). False when the last frame is known to have
  /// waited (its packet was filled by the next frame's bytes): a bound on its time, but no
  /// measure of the line, which it would bias.
  bool last_is_delay = true;
};

class SampleClock {
 public:
  explicit SampleClock(SampleClockParams params = {}) : params_(params) {}

  /// The n samples whose last bytes arrived in one chunk at arrival_s (host monotonic clock,
  /// seconds), oldest first; bytes_lost if the decoder skipped bytes since the previous chunk
  /// (a frame may be missing). Writes the times of the samples not yet timed to out and returns
  /// how many: pending + n, or 0 while the period is unknown (the first chunk holding several
  /// samples: its samples are timed with the next chunk's). out must hold pending() + n.
  std::size_t time_chunk(double arrival_s, std::size_t n, std::span<double> out,
                         bool bytes_lost = false) {
    return time_chunk(ChunkBounds{.last_s = arrival_s}, n, out, bytes_lost);
  }
  /// The same with more known of the chunk than its arrival (ClocklessTiming: the bytes around
  /// its samples).
  std::size_t time_chunk(const ChunkBounds& bounds, std::size_t n, std::span<double> out,
                         bool bytes_lost = false);

  /// Forgets the stream's timing (period, offset, least-delay line) and starts again with the
  /// next chunk as if it were the first, keeping the counters: what it learned was wrong.
  void start_over(const SampleClockParams& params);

  /// Samples given to time_chunk() and not timed yet.
  std::size_t pending() const { return pending_n_; }
  /// The fitted period, s (0 until known).
  double period_s() const { return period_s_; }
  /// The creep in use (see SampleClockParams::creep).
  double creep() const { return creep_; }
  const SampleClockCounters& counters() const { return counters_; }

 private:
  /// Adds the point (index, bound_s): sample `index` was taken by bound_s at the latest (its
  /// chunk's arrival, or the tighter bound its bytes give); the fit forgets with the chunks'
  /// arrivals (now_s).
  void fit(double bound_s, double index, double now_s);
  void watch_for_loss(double arrival_s, double lateness_s);
  /// Sample j of a chunk of n was taken no later than this: n − 1 − j periods before its
  /// arrival, and j periods after its first byte could have been sent.
  struct ChunkLatest {
    double arrival_s, first_sent_by_s, period_s;
    std::size_t n;
    double operator()(std::size_t j) const;
  };
  std::size_t time_with_period(const ChunkBounds& bounds, std::size_t n, double* out);
  /// After a pause: each sample at its latest, the periods between counted as missing.
  void place_after_pause(const ChunkLatest& latest, double* out);
  /// Each sample a step after the one before, under the least-delay line and its latest.
  void place_under_line(const ChunkLatest& latest, double step, double* out);
  /// The chunk as a point of the fit and of the least-delay line; watches for a loss.
  void learn_from_chunk(const ChunkBounds& bounds, std::size_t n, double period, const double* out);
  void remember_least_delay(double bound_s, double index, double now_s);  ///< as fit()
  void fit_envelope();  ///< the least-delayed chunks' slope, when the delays changed
  void watch_from(double arrival_s, bool after_held_read);  ///< a loss is suspected
  void set_period(double period_s);                         ///< rate-limited once the fit is mature
  /// The line's time at index 0, for a line rising by step_s a sample; +inf when unknown.
  double least_delay_offset_s(double step_s) const;

  SampleClockParams params_;
  SampleClockCounters counters_;
  bool started_ = false;
  double period_s_ = 0.0;
  double period_set_s_ = 0.0;  ///< arrival when period_s_ was last set
  double last_t_s_ = 0.0;      ///< time given to the latest sample
  double index_ = -1.0;        ///< device sample index of the latest sample (missing ones counted)
  double skip_ = 0.0;          ///< periods to skip before the next sample (a loss just found)
  std::size_t pending_n_ = 0;
  double pending_arrival_s_ = 0.0;

  // Exponentially weighted least squares of arrival time over sample index.
  double fit_start_s_ = 0.0;
  double fit_last_s_ = 0.0;
  double weight_ = 0.0, mean_index_ = 0.0, mean_arrival_s_ = 0.0;
  double index_var_ = 0.0, covariance_ = 0.0, arrival_var_ = 0.0;
  double creep_ = 1e-2;  ///< the creep in use: params_.creep, or more while the fit is young

  // Least lateness (arrival minus the estimate of the chunk's last sample) in two half windows,
  // watched after bytes were lost.
  int loss_blocks_left_ = 0;  ///< half windows still to watch; 0: no loss suspected
  int loss_blocks_seen_ = 0;
  bool loss_after_held_read_ = false;  ///< the watch began with a held-up read, not lost bytes
  double block_start_s_ = 0.0;
  double block_min_s_ = 1e300, previous_block_min_s_ = 1e300;
  double raise_s_ = 0.0;  ///< still to add to the coming samples' times: the estimate ran early

  // The least-delayed chunk of each envelope block: (index of its last sample, arrival).
  struct EnvelopePoint {
    double index = 0.0, arrival_s = 0.0;
  };
  static constexpr std::size_t kEnvelopeBlocks = 40;
  static constexpr std::size_t kEnvelopeBlocksForPeriod = 8;  ///< 4 s: fewer tell no slope
  static constexpr int kEnvelopeRounds = 8;  ///< refits through the points near the line, at most
  double arrival_period_s_ = 0.0;            ///< slope of all arrivals, s
  double envelope_period_s_ = 0.0;  ///< slope of the least-delayed chunks, s; 0 while not used
  std::array<EnvelopePoint, kEnvelopeBlocks> envelope_{};
  std::size_t envelope_count_ = 0, envelope_next_ = 0;  ///< ring of the finished blocks
  EnvelopePoint envelope_block_{};                      ///< the block being filled
  bool envelope_block_empty_ = true;
  double envelope_block_start_s_ = 0.0;
};

}  // namespace imutrack
