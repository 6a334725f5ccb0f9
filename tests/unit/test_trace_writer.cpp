// trace.csv's writer: the tick records rows into a ring of blocks and a
// thread writes them. What a run's trace holds must not depend on that: the
// same text as each row formatted in turn, every row recorded before close()
// or the destructor in the file, a failed write reported by finish() however
// few rows were recorded, and a writer that falls behind (a slow disk, here
// a pipe read slowly) making the tick wait rather than lose or reorder rows.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "temp_dir.h"
#include "vsnet/common/format_double.h"
#include "vsnet/runner/trace_writer.h"

namespace {
namespace fs = std::filesystem;
using vsnet::TraceRow;
using vsnet::TraceWriter;

fs::path temp_dir(const std::string& name) { return vsnet::test::temp_dir("trace_writer_" + name); }

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Eigen::Isometry3d random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return pose;
}

// Rows with numbers of every kind the shortest form has to get right.
std::vector<TraceRow> rows(int n, std::size_t obstacles, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const double special[] = {0.0, -0.0, 1e-310, 5e-324, 1e300, 0.1, 1.0 / 3.0, std::numeric_limits<double>::infinity()};
  std::vector<TraceRow> out(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    TraceRow& r = out[static_cast<std::size_t>(k)];
    r.t = 0.001 * k;
    r.q = Eigen::VectorXd::NullaryExpr(7, [&] { return u(rng); });
    r.dq = Eigen::VectorXd::NullaryExpr(7, [&] { return u(rng); });
    r.cmd_dq = Eigen::VectorXd::NullaryExpr(7, [&] { return u(rng); });
    r.cmd_dq[k % 7] = special[k % 8];
    r.tool = random_pose(rng);
    r.s_star = u(rng), r.cross_track_m = u(rng);
    r.v_ref = Eigen::Vector3d(u(rng), u(rng), u(rng));
    r.w_ref = Eigen::Vector3d(u(rng), u(rng), u(rng));
    r.min_clearance_m = k % 5 == 0 ? std::numeric_limits<double>::infinity() : u(rng);
    r.controller_us = 1e-3 * k;
    for (std::size_t o = 0; o < obstacles; ++o) r.obstacles.push_back(random_pose(rng));
  }
  return out;
}

// What the trace held before the thread: each row formatted in turn.
std::string expected_text(const std::vector<TraceRow>& rows, const std::vector<std::string>& moving) {
  std::string text;
  for (const auto& c : TraceWriter::header(7)) text += (text.empty() ? "" : ",") + c;
  for (const auto& c : TraceWriter::obstacle_columns(moving)) text += "," + c;
  text += '\n';
  auto pose = [&](const Eigen::Isometry3d& p) {
    const Eigen::Quaterniond q(p.linear());
    return std::vector<double>{p.translation().x(), p.translation().y(), p.translation().z(), q.w(), q.x(), q.y(), q.z()};
  };
  for (const TraceRow& r : rows) {
    std::vector<double> v{r.t};
    for (const Eigen::VectorXd* x : {&r.q, &r.dq, &r.cmd_dq}) v.insert(v.end(), x->data(), x->data() + x->size());
    for (double x : pose(r.tool)) v.push_back(x);
    v.insert(v.end(), {r.s_star, r.cross_track_m, r.v_ref.x(), r.v_ref.y(), r.v_ref.z(), r.w_ref.x(), r.w_ref.y(),
                       r.w_ref.z(), r.min_clearance_m, r.controller_us});
    for (const auto& o : r.obstacles)
      for (double x : pose(o)) v.push_back(x);
    for (std::size_t i = 0; i < v.size(); ++i) text += (i ? "," : "") + vsnet::format_double(v[i]);
    text += '\n';
  }
  return text;
}

// Row counts around the block and ring sizes: none, a part block, exactly
// full blocks, more rows than the ring holds (its blocks reused).
TEST(TraceWriter, TheFileIsEachRowFormattedInTurn) {
  const int B = static_cast<int>(TraceWriter::kBlockRows), ring = B * static_cast<int>(TraceWriter::kBlocks);
  const std::vector<std::string> moving{"ball", "ball", "a box"};
  const fs::path dir = temp_dir("text");
  for (int n : {0, 1, B - 1, B, B + 1, ring, 3 * ring + 17}) {
    for (std::size_t obstacles : {std::size_t{0}, moving.size()}) {
      const std::vector<std::string> names(moving.begin(), moving.begin() + static_cast<long>(obstacles));
      const std::vector<TraceRow> in = rows(n, obstacles);
      const fs::path path = dir / ("trace_" + std::to_string(n) + "_" + std::to_string(obstacles) + ".csv");
      TraceWriter trace;
      trace.open(path.string(), 7, names);
      for (const TraceRow& r : in) trace.write(r);
      trace.finish();
      EXPECT_FALSE(trace.is_open());
      EXPECT_EQ(read_all(path), expected_text(in, names)) << n << " rows, " << obstacles << " obstacles";
    }
  }
}

// A run ended by an exception destroys its Simulation mid-way: the
// destructor writes every recorded row; so does close(), and a writer opened
// again writes its new file whole.
TEST(TraceWriter, CloseAndTheDestructorKeepEveryRecordedRow) {
  const fs::path dir = temp_dir("close");
  const int n = static_cast<int>(TraceWriter::kBlockRows) + 5;
  const std::vector<TraceRow> in = rows(n, 0);
  {
    TraceWriter trace;
    trace.open((dir / "destroyed.csv").string(), 7);
    for (const TraceRow& r : in) trace.write(r);
  }
  EXPECT_EQ(read_all(dir / "destroyed.csv"), expected_text(in, {}));
  TraceWriter trace;
  trace.open((dir / "closed.csv").string(), 7);
  for (const TraceRow& r : in) trace.write(r);
  trace.close();
  trace.write(in.front());  // closed: ignored
  EXPECT_EQ(read_all(dir / "closed.csv"), expected_text(in, {}));
  const std::vector<TraceRow> again = rows(3, 0, 11);
  trace.open((dir / "again.csv").string(), 7);
  for (const TraceRow& r : again) trace.write(r);
  trace.finish();
  EXPECT_EQ(read_all(dir / "again.csv"), expected_text(again, {}));
  EXPECT_EQ(read_all(dir / "closed.csv"), expected_text(in, {}));
}

// /dev/full fails every write with ENOSPC: one row still in the tick's
// block, and more rows than the ring holds, both end in finish() throwing.
TEST(TraceWriter, AFailedWriteThrowsAtFinishHoweverManyRows) {
  for (int n : {0, 1, 5 * static_cast<int>(TraceWriter::kBlockRows * TraceWriter::kBlocks)}) {
    TraceWriter trace;
    trace.open("/dev/full", 7);
    for (const TraceRow& r : rows(n, 0)) trace.write(r);
    try {
      trace.finish();
      FAIL() << "finish() reported a cut trace of " << n << " rows as written";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("/dev/full: cannot write the trace (No space left on device)"),
                std::string::npos)
          << e.what();
    }
  }
}

// A writer slower than the tick (a pipe read 4 kB at a time, 1 ms apart):
// the tick waits for a free block; no row is lost or reordered.
TEST(TraceWriter, ASlowWriterMakesTheTickWaitNotLoseRows) {
  const fs::path fifo = temp_dir("slow") / "trace.fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] {
    std::FILE* in = std::fopen(fifo.c_str(), "r");
    if (!in) return;
    char chunk[4096];
    for (std::size_t n; (n = std::fread(chunk, 1, sizeof chunk, in)) > 0;) {
      got.append(chunk, n);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::fclose(in);
  });
  const std::vector<TraceRow> in = rows(static_cast<int>(3 * TraceWriter::kBlockRows * TraceWriter::kBlocks), 1);
  TraceWriter trace;
  trace.open(fifo.string(), 7, {"ball"});
  for (const TraceRow& r : in) trace.write(r);
  trace.finish();
  reader.join();
  EXPECT_EQ(got, expected_text(in, {"ball"}));
}

// The thread's CPU time is what formatting costs the run (result.json's
// timing.trace_writer_cpu_ms): it grows with the rows, 0 before any.
TEST(TraceWriter, ReportsTheThreadsCpuTime) {
  TraceWriter trace;
  EXPECT_EQ(trace.writer_cpu_s(), 0.0);
  trace.open((temp_dir("cpu") / "trace.csv").string(), 7);
  for (const TraceRow& r : rows(4000, 0)) trace.write(r);
  trace.finish();
  EXPECT_GT(trace.writer_cpu_s(), 0.0);
  EXPECT_LT(trace.writer_cpu_s(), 10.0);
}

TEST(TraceWriter, ARowOfTheWrongShapeIsALogicError) {
  TraceWriter trace;
  trace.open((temp_dir("shape") / "trace.csv").string(), 7, {"ball"});
  std::vector<TraceRow> in = rows(2, 0);
  EXPECT_THROW(trace.write(in[0]), std::logic_error);  // no obstacle pose
  in = rows(2, 1);
  in[1].dq.resize(6);
  EXPECT_NO_THROW(trace.write(in[0]));
  EXPECT_THROW(trace.write(in[1]), std::logic_error);
  EXPECT_NO_THROW(trace.finish());
}

}  // namespace
