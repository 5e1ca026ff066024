#pragma once
/// \file trace_writer.hpp
/// The optional CSV trace of the run: every `every`-th tick, one row
/// (t s, tick, q rad, qd rad/s, applied tau N m, q_des rad, safe_stop 0/1),
/// with a column per joint of each (q1_rad .. qn_rad, ...); with `true_state`
/// also the plant's true q and qd (q1_true_rad .., qd1_true_rad_s ..) before
/// safe_stop, for runs whose sensors are not ideal (q, qd are what the
/// controller measured). The run's last sample is always written, whatever
/// `every` (the safe-stop row, or the last tick of a completed run).
/// Written by the publisher thread, never the real-time one. Nothing is lost
/// silently: failed writes and rows missing after telemetry drops are counted.

#include <cstdint>
#include <cstdio>
#include <string>

#include "loop/tick_sample.hpp"

namespace rrr {

class TraceWriter {
 public:
  /// Opens `path` for writing and writes the header for an arm of `joints`
  /// joints (1..kMaxJoints); throws std::runtime_error naming the path if it
  /// cannot, std::invalid_argument for a bad joint count. Start-up only.
  TraceWriter(const std::string& path, long every, int joints, bool true_state = false);
  ~TraceWriter();
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;

  /// Writes the sample's row if its tick is a multiple of `every` or it is a
  /// safe stop; keeps any other as the pending last sample.
  void write(const TickSample& s) noexcept;
  /// Writes the pending last sample (if not yet written), flushes and closes;
  /// false if any write, the flush or the close failed.
  bool close() noexcept;

  const std::string& path() const noexcept { return path_; }
  std::int64_t rows() const noexcept { return rows_; }
  std::int64_t write_errors() const noexcept { return write_errors_; }
  /// Rows that should be in the trace but never reached it (telemetry
  /// samples dropped by the loop when the ring was full).
  std::int64_t missing_rows() const noexcept { return missing_rows_; }

 private:
  std::string path_;
  long every_;
  int joints_;
  bool true_state_;
  std::FILE* file_ = nullptr;
  TickSample pending_{};      // the last sample seen, when its row is not written
  bool has_pending_ = false;
  void write_row(const TickSample& s) noexcept;
  std::int64_t rows_ = 0, write_errors_ = 0, missing_rows_ = 0;
  std::int64_t next_row_tick_ = 0;  // the tick the next row should have
};

}  // namespace rrr
