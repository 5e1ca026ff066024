#include "lcm_bridge/trace_writer.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace rrr {

TraceWriter::TraceWriter(const std::string& path, long every, int joints, bool true_state)
    : path_(path), every_(every < 1 ? 1 : every), joints_(joints), true_state_(true_state) {
  if (joints < 1 || joints > kMaxJoints) {
    throw std::invalid_argument("trace: " + std::to_string(joints) + " joints (1.." + std::to_string(kMaxJoints) + ")");
  }
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write trace " + path + ": " + std::strerror(errno));
  std::string header = "t_s,tick";
  for (const char* col : {"q%d_rad", "qd%d_rad_s", "tau%d_nm", "q%d_des_rad", "q%d_true_rad", "qd%d_true_rad_s"}) {
    if (!true_state && std::strstr(col, "true")) continue;
    for (int i = 1; i <= joints; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, col, i);
      header += std::string(",") + name;
    }
  }
  header += ",safe_stop\n";
  if (std::fputs(header.c_str(), file_) < 0) ++write_errors_;
}

TraceWriter::~TraceWriter() { close(); }

void TraceWriter::write(const TickSample& s) noexcept {
  if (!file_) return;
  if (s.tick % every_ != 0 && !s.safe_stop) {
    pending_ = s;  // written at close() if it turns out to be the last
    has_pending_ = true;
    return;
  }
  has_pending_ = false;
  if (s.tick > next_row_tick_) missing_rows_ += (s.tick - next_row_tick_ + every_ - 1) / every_;
  next_row_tick_ = (s.tick / every_ + 1) * every_;
  write_row(s);
}

void TraceWriter::write_row(const TickSample& s) noexcept {
  int rc = std::fprintf(file_, "%.9f,%lld", s.t, static_cast<long long>(s.tick));
  for (const double* a : {s.q, s.qd, s.tau, s.q_d, s.q_true, s.qd_true}) {
    if (!true_state_ && (a == s.q_true || a == s.qd_true)) continue;
    for (int i = 0; i < joints_; ++i) rc = rc < 0 ? rc : std::fprintf(file_, ",%.17g", a[i]);
  }
  rc = rc < 0 ? rc : std::fprintf(file_, ",%d\n", s.safe_stop ? 1 : 0);
  if (rc < 0) ++write_errors_;
  ++rows_;
}

bool TraceWriter::close() noexcept {
  if (!file_) return write_errors_ == 0;
  if (has_pending_) {
    write_row(pending_);
    has_pending_ = false;
  }
  if (std::fflush(file_) != 0 || std::ferror(file_)) ++write_errors_;
  if (std::fclose(file_) != 0) ++write_errors_;
  file_ = nullptr;
  return write_errors_ == 0;
}

}  // namespace rrr
