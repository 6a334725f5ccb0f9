#pragma once
// trace.csv: one row per control tick (ARCHITECTURE.md Part 1). Columns may be
// appended, never inserted. Numbers use the shortest round-trip text.

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vsnet {

struct TraceRow {
  double t = 0.0;
  Eigen::VectorXd q, dq, cmd_dq;
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();
  double s_star = 0.0, cross_track_m = 0.0;
  Eigen::Vector3d v_ref = Eigen::Vector3d::Zero(), w_ref = Eigen::Vector3d::Zero();
  double min_clearance_m = 0.0, controller_us = 0.0;
  /// World poses of the moving obstacles at t, in the order the writer was
  /// opened with (their true poses: what a replay draws). Empty in a static world.
  std::vector<Eigen::Isometry3d> obstacles;
};

/// The row's numbers in trace.csv's contract columns (header(dof): t, q, dq,
/// cmd_dq, the tool's x y z qw qx qy qz, s_star, cross_track_m, v_ref, w_ref,
/// min_clearance_m, controller_us) from `out` on; returns the end. What the
/// file and the Python module's in-memory trace both hold.
double* put_trace_numbers(const TraceRow& row, double* out);
/// A pose as trace.csv's 7 obstacle columns (x, y, z, qw, qx, qy, qz).
double* put_trace_pose(const Eigen::Isometry3d& pose, double* out);

// The tick only copies a row's numbers into a block of rows (write());
// a thread of the writer's own formats full blocks and writes them, so the
// shortest round-trip text (~70 numbers a row, ~1.8 us) is not in the
// control tick's time. The tick waits only when every block is full (the
// thread a whole buffer behind). The bytes written are what one thread
// formatting row by row wrote.
class TraceWriter {
 public:
  TraceWriter();
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;
  ~TraceWriter();
  /// Opens `path` and writes the header for `dof` joints, and 7 columns
  /// per moving obstacle named in `moving_obstacles` (appended after the
  /// contract's columns: obstacle_columns()); starts the writing thread;
  /// throws on failure.
  void open(const std::string& path, int dof, const std::vector<std::string>& moving_obstacles = {});
  bool is_open() const { return file_ != nullptr; }
  /// Records one row (q, dq, cmd_dq of `dof` entries, the obstacles of the
  /// header: std::logic_error otherwise). Its text is written later, in order.
  void write(const TraceRow& row);
  /// Writes every recorded row, joins the thread and closes the file (never
  /// throws; the destructor calls it: a run ended by an exception keeps
  /// every row it recorded).
  void close();
  /// close(), then throws std::runtime_error if any write since open()
  /// failed (a full disk): a run never ends "reached" beside a cut trace.
  void finish();
  /// [s] CPU time of the writing thread so far (formatting and writing the
  /// rows; up to the last full block while it runs, all of it after close()).
  double writer_cpu_s() const;

  static std::vector<std::string> header(int dof);
  /// The columns of the moving obstacles' poses: per obstacle
  /// `obstacle.NAME.x, .y, .z, .qw, .qx, .qy, .qz` (world frame; the pose
  /// a scenario's `pose` and keyframes give, as a quaternion). NAME is the
  /// obstacle's name with every character outside [A-Za-z0-9_-] as '_' (the
  /// header stays plain CSV), and `#k` (k from 2) appended to a later one
  /// that would repeat an earlier one's name.
  static std::vector<std::string> obstacle_columns(const std::vector<std::string>& moving_obstacles);

  /// Rows in a block, and blocks in the ring (public for the tests).
  static constexpr std::size_t kBlockRows = 256, kBlocks = 4;

 private:
  struct Ring;  // the blocks, the thread and what they share
  void hand_over();  // the tick's full block to the thread; waits for a free one
  void drain();      // the thread's loop
  std::size_t format_rows(const double* values, std::size_t rows, char* out) const;
  static constexpr std::size_t kNumberRoom = 32;  // to_chars' room; the longest shortest double is 24
  std::FILE* file_ = nullptr;
  std::string path_;
  int write_error_ = 0;  // errno of the first failed write, 0 if none (read after the join)
  int dof_ = 0;
  std::size_t obstacles_ = 0;  // moving obstacles in each row
  std::size_t columns_ = 0;    // numbers in each row
  double* next_ = nullptr;     // where the next row's numbers go (the tick's block)
  std::size_t rows_ = 0;       // rows in the tick's block
  std::unique_ptr<Ring> ring_;
};

/// A trace file that cannot be read: bad input (exit 2), not a fault.
class TraceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A trace read back: the header and the numeric rows (for `vsnet check`).
struct TraceTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const;  // -1 when absent
};
/// Reads a trace.csv; throws TraceError "FILE:LINE: ..." on bad rows.
TraceTable read_trace(const std::string& path);

}  // namespace vsnet
