#include "vsnet/runner/trace_writer.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>  // to_chars, from_chars
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <condition_variable>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "vsnet/common/thread_cpu_time.h"


namespace vsnet {

std::vector<std::string> TraceWriter::header(int dof) {
  std::vector<std::string> h = {"t"};
  for (const char* prefix : {"q", "dq", "cmd_dq"})
    for (int i = 1; i <= dof; ++i) h.push_back(prefix + std::to_string(i));
  for (const char* c : {"tool_x", "tool_y", "tool_z", "tool_qw", "tool_qx", "tool_qy", "tool_qz",
                        "s_star", "cross_track_m", "v_ref_x", "v_ref_y", "v_ref_z", "w_ref_x",
                        "w_ref_y", "w_ref_z", "min_clearance_m", "controller_us"})
    h.emplace_back(c);
  return h;
}

std::vector<std::string> TraceWriter::obstacle_columns(const std::vector<std::string>& moving_obstacles) {
  std::vector<std::string> names, columns;
  for (const std::string& name : moving_obstacles) {
    std::string plain = name;
    for (char& c : plain) {
      const bool kept = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
      if (!kept) c = '_';
    }
    std::string unique = plain;
    for (int k = 2; std::find(names.begin(), names.end(), unique) != names.end(); ++k)
      unique = plain + "#" + std::to_string(k);
    names.push_back(unique);
    for (const char* c : {"x", "y", "z", "qw", "qx", "qy", "qz"}) columns.push_back("obstacle." + unique + "." + c);
  }
  return columns;
}

// The ring: kBlocks blocks of kBlockRows rows, filled by the tick in turn
// and written by the thread in the same order. Block k % kBlocks holds the
// k-th block handed over; the tick may fill it while fewer than kBlocks
// blocks wait for the thread (handed - written < kBlocks).
struct TraceWriter::Ring {
  explicit Ring(std::size_t columns) {
    // zeroed now: the pages are touched here, not on the tick's first rows
    for (auto& block : blocks) block.assign(kBlockRows * columns, 0.0);
  }
  double* block(std::size_t k) { return blocks[k % kBlocks].data(); }

  std::array<std::vector<double>, kBlocks> blocks;
  std::array<std::size_t, kBlocks> rows{};  // rows in each handed-over block
  std::mutex mutex;
  std::condition_variable filled, freed;  // a block to write; a block written
  std::size_t handed = 0, written = 0;    // blocks handed to the thread, written by it
  bool stop = false;                      // no more blocks: the thread ends when written == handed
  std::atomic<double> cpu_s{0.0};         // the thread's CPU time after its last block
  std::thread thread;
};

TraceWriter::TraceWriter() = default;

TraceWriter::~TraceWriter() { close(); }

void TraceWriter::open(const std::string& path, int dof, const std::vector<std::string>& moving_obstacles) {
  close();
  ring_.reset();  // the last file's thread and its CPU time
  dof_ = dof;
  obstacles_ = moving_obstacles.size();
  columns_ = header(dof).size() + 7 * obstacles_;
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error(path + ": cannot write the trace: " + std::strerror(errno));
  // the thread hands stdio a block (~40 kB) at a time; 1 MiB of buffer makes
  // a write(2) every ~1,300 rows. The bytes written are the same.
  std::setvbuf(file_, nullptr, _IOFBF, std::size_t{1} << 20);
  path_ = path;
  write_error_ = 0;
  std::string head;
  for (const auto& c : header(dof)) head += (head.empty() ? "" : ",") + c;
  for (const auto& c : obstacle_columns(moving_obstacles)) head += "," + c;
  head += '\n';
  if (std::fputs(head.c_str(), file_) == EOF && write_error_ == 0) write_error_ = errno;
  try {
    ring_ = std::make_unique<Ring>(columns_);
    ring_->thread = std::thread([this] { drain(); });
  } catch (...) {  // no thread: no trace
    std::fclose(file_);
    file_ = nullptr;
    ring_.reset();
    throw;
  }
  next_ = ring_->block(0);
  rows_ = 0;
}

double* put_trace_pose(const Eigen::Isometry3d& pose, double* out) {
  const Eigen::Quaterniond quat(pose.linear());
  for (int i = 0; i < 3; ++i) *out++ = pose.translation()[i];
  *out++ = quat.w();
  *out++ = quat.x();
  *out++ = quat.y();
  *out++ = quat.z();
  return out;
}

namespace {

double* put_vector(double* out, const Eigen::Ref<const Eigen::VectorXd>& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) *out++ = v[i];
  return out;
}

}  // namespace

double* put_trace_numbers(const TraceRow& r, double* out) {
  *out++ = r.t;
  for (const Eigen::VectorXd* v : {&r.q, &r.dq, &r.cmd_dq}) out = put_vector(out, *v);
  out = put_trace_pose(r.tool, out);
  *out++ = r.s_star;
  *out++ = r.cross_track_m;
  out = put_vector(out, r.v_ref);
  out = put_vector(out, r.w_ref);
  *out++ = r.min_clearance_m;
  *out++ = r.controller_us;
  return out;
}

void TraceWriter::write(const TraceRow& r) {
  if (!file_) return;
  if (r.obstacles.size() != obstacles_)
    throw std::logic_error("trace row with " + std::to_string(r.obstacles.size()) + " obstacle poses, header " +
                           std::to_string(obstacles_));
  if (r.q.size() != dof_ || r.dq.size() != dof_ || r.cmd_dq.size() != dof_)
    throw std::logic_error("trace row with " + std::to_string(r.q.size()) + "/" + std::to_string(r.dq.size()) + "/" +
                           std::to_string(r.cmd_dq.size()) + " joints, header " + std::to_string(dof_));
  double* out = put_trace_numbers(r, next_);
  for (const Eigen::Isometry3d& pose : r.obstacles) out = put_trace_pose(pose, out);
  next_ = out;
  if (++rows_ == kBlockRows) hand_over();
}

void TraceWriter::hand_over() {
  Ring& ring = *ring_;
  {
    std::unique_lock<std::mutex> lock(ring.mutex);
    ring.rows[ring.handed % kBlocks] = rows_;
    ++ring.handed;
    ring.filled.notify_one();
    // the next block is free unless the thread is a whole ring behind
    ring.freed.wait(lock, [&] { return ring.handed - ring.written < kBlocks; });
  }
  next_ = ring.block(ring.handed);
  rows_ = 0;
}

// The thread: each handed-over block's rows as text, in order, until close().
void TraceWriter::drain() {
  Ring& ring = *ring_;
  std::vector<char> text;
  try {
    text.resize(kBlockRows * columns_ * (kNumberRoom + 1));
  } catch (const std::bad_alloc&) {
    write_error_ = ENOMEM;  // the blocks are still taken and returned: the tick never waits for ever
  }
  for (;;) {
    std::size_t k = 0, rows = 0;
    {
      std::unique_lock<std::mutex> lock(ring.mutex);
      ring.filled.wait(lock, [&] { return ring.written < ring.handed || ring.stop; });
      if (ring.written == ring.handed) break;
      k = ring.written;
      rows = ring.rows[k % kBlocks];
    }
    if (!text.empty()) {
      const std::size_t size = format_rows(ring.block(k), rows, text.data());
      if (std::fwrite(text.data(), 1, size, file_) != size && write_error_ == 0) write_error_ = errno;
    }
    ring.cpu_s.store(thread_cpu_seconds(), std::memory_order_relaxed);
    std::lock_guard<std::mutex> lock(ring.mutex);
    ++ring.written;
    ring.freed.notify_one();
  }
}

// The rows' text into `out` (room for kNumberRoom + 1 characters a number):
// append_double's text (format_double.h), written in place rather than
// appended to a string number by number. Returns its length.
std::size_t TraceWriter::format_rows(const double* values, std::size_t rows, char* out) const {
  char* const start = out;
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns_; ++c) {
      out = std::to_chars(out, out + kNumberRoom, *values++).ptr;
      *out++ = c + 1 < columns_ ? ',' : '\n';
    }
  }
  return static_cast<std::size_t>(out - start);
}

void TraceWriter::close() {
  if (ring_ && ring_->thread.joinable()) {
    {
      std::lock_guard<std::mutex> lock(ring_->mutex);
      if (rows_ > 0) {  // the rows of the tick's block, not yet full
        ring_->rows[ring_->handed % kBlocks] = rows_;
        ++ring_->handed;
      }
      ring_->stop = true;
      ring_->filled.notify_one();
    }
    ring_->thread.join();
    rows_ = 0;
    next_ = nullptr;
  }
  if (file_ && std::fclose(file_) != 0 && write_error_ == 0) write_error_ = errno;
  file_ = nullptr;
}

void TraceWriter::finish() {
  close();
  if (write_error_ != 0)
    throw std::runtime_error(path_ + ": cannot write the trace (" + std::strerror(write_error_) +
                             "): it is incomplete");
}

double TraceWriter::writer_cpu_s() const {
  return ring_ ? ring_->cpu_s.load(std::memory_order_relaxed) : 0.0;
}

int TraceTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

TraceTable read_trace(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw TraceError(path + ": cannot open the trace");
  TraceTable table;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (table.columns.empty()) {
      for (auto& c : cells) {
        // tolerate "t, q1, ..." with spaces after commas
        c.erase(0, c.find_first_not_of(' '));
        table.columns.push_back(c);
      }
      continue;
    }
    if (cells.size() != table.columns.size())
      throw TraceError(path + ":" + std::to_string(line_no) + ": expected " +
                               std::to_string(table.columns.size()) + " columns, got " +
                               std::to_string(cells.size()));
    std::vector<double> row(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const char* b = cells[i].data();
      while (*b == ' ') ++b;
      const char* const stop = cells[i].data() + cells[i].size();
      auto [end, ec] = std::from_chars(b, stop, row[i]);
      while (end < stop && *end == ' ') ++end;
      // the whole cell: "0.5abc" is not 0.5, nor "0x10" 0; +inf only where the
      // writer puts it (min_clearance_m of a scene without obstacles)
      const bool infinite_clearance = table.columns[i] == "min_clearance_m" && row[i] > 0 && std::isinf(row[i]);
      if (ec != std::errc() || end != stop || (!std::isfinite(row[i]) && !infinite_clearance))
        throw TraceError(path + ":" + std::to_string(line_no) + ": column " +
                                 table.columns[i] + ": expected a finite number, got \"" +
                                 cells[i] + "\"");
    }
    table.rows.push_back(std::move(row));
  }
  if (table.columns.empty()) throw TraceError(path + ": the trace is empty");
  return table;
}

}  // namespace vsnet
