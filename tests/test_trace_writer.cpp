// TraceWriter: rows as documented, every every-th tick; rows missing after
// telemetry drops are counted; a failing file is reported, not ignored.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lcm_bridge/trace_writer.hpp"

using rrr::TickSample;
using rrr::TraceWriter;

namespace {

TickSample sample(std::int64_t k, int joints = 3) {
  TickSample s;
  s.tick = k;
  s.t = 1e-3 * static_cast<double>(k);
  s.joints = joints;
  for (int i = 0; i < joints; ++i) {
    s.q[i] = k + 0.1 * i;
    s.qd[i] = -k - 0.1 * i;
    s.tau[i] = 2.0 * k + i;
    s.q_d[i] = 0.5 * k + i;
  }
  return s;
}

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST_CASE("the trace holds every every-th tick with its values, and the safe-stop flag", "[trace]") {
  {
    TraceWriter w("trace.csv", 2, 3);
    for (int k = 0; k < 6; ++k) w.write(sample(k));
    TickSample last = sample(6);
    last.safe_stop = true;
    w.write(last);
    CHECK(w.close());
    CHECK(w.rows() == 4);
    CHECK(w.missing_rows() == 0);
  }
  const auto l = lines("trace.csv");
  REQUIRE(l.size() == 5);
  CHECK(l[0] ==
        "t_s,tick,q1_rad,q2_rad,q3_rad,qd1_rad_s,qd2_rad_s,qd3_rad_s,tau1_nm,tau2_nm,tau3_nm,q1_des_rad,q2_des_rad,"
        "q3_des_rad,safe_stop");
  CHECK(l[2] == "0.002000000,2,2,2.1000000000000001,2.2000000000000002,-2,-2.1000000000000001,-2.2000000000000002,4,5,6,"
                "1,2,3,0");
  CHECK(l[4].substr(0, 13) == "0.006000000,6");
  CHECK(l[4].back() == '1');
}

TEST_CASE("a six-joint trace has a column per joint of each quantity, in the header and every row", "[trace]") {
  {
    TraceWriter w("trace6.csv", 1, 6);
    w.write(sample(3, 6));
    CHECK(w.close());
  }
  const auto l = lines("trace6.csv");
  REQUIRE(l.size() == 2);
  CHECK(l[0] ==
        "t_s,tick,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad,qd1_rad_s,qd2_rad_s,qd3_rad_s,qd4_rad_s,qd5_rad_s,qd6_rad_s,"
        "tau1_nm,tau2_nm,tau3_nm,tau4_nm,tau5_nm,tau6_nm,q1_des_rad,q2_des_rad,q3_des_rad,q4_des_rad,q5_des_rad,"
        "q6_des_rad,safe_stop");
  // 2 + 4 x 6 + 1 fields; tau6 = 2 k + 5 = 11, q6_des = 0.5 k + 5 = 6.5.
  std::vector<std::string> cells;
  std::stringstream ss(l[1]);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  REQUIRE(cells.size() == 27);
  CHECK(cells[2 + 12 + 5] == "11");
  CHECK(cells[2 + 18 + 5] == "6.5");
  // kMaxJoints (7) is the most; 8 is refused, naming the count.
  CHECK_NOTHROW(TraceWriter("trace7.csv", 1, 7));
  CHECK_THROWS_WITH(TraceWriter("trace8.csv", 1, 8), Catch::Contains("8 joints"));
}

TEST_CASE("rows missing after telemetry drops are counted", "[trace]") {
  TraceWriter w("gaps.csv", 1, 3);
  for (int k : {0, 1, 2, 5, 6, 10}) w.write(sample(k));  // 3, 4 and 7, 8, 9 were dropped
  CHECK(w.close());
  CHECK(w.rows() == 6);
  CHECK(w.missing_rows() == 5);
  TraceWriter w2("gaps2.csv", 5, 3);
  for (int k : {0, 5, 20}) w2.write(sample(k));  // rows 10 and 15 missing; others not due
  CHECK(w2.missing_rows() == 2);
}

TEST_CASE("write failures are counted and close() reports them", "[trace]") {
  TraceWriter w("/dev/full", 1, 3);
  for (int k = 0; k < 20000; ++k) w.write(sample(k));  // more than a stdio buffer
  CHECK_FALSE(w.close());
  CHECK(w.write_errors() > 0);
  CHECK_THROWS_WITH(TraceWriter("/nonexistent/dir/trace.csv", 1, 3),
                    Catch::Contains("cannot write trace /nonexistent/dir/trace.csv"));
}
