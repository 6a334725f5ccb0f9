#include "vsnet/runner/trace_writer.h"

#include <algorithm>
#include <charconv>  // from_chars
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "vsnet/common/format_double.h"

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

TraceWriter::~TraceWriter() { close(); }

void TraceWriter::open(const std::string& path, int dof, const std::vector<std::string>& moving_obstacles) {
  close();
  obstacles_ = moving_obstacles.size();
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error(path + ": cannot write the trace: " + std::strerror(errno));
  // a row is ~800 bytes: stdio's 4 KiB buffer made a write(2) every five
  // ticks, a system call inside the timed tick (dear in a VM); 1 MiB makes
  // it one every ~1,300 rows. The bytes written are the same.
  std::setvbuf(file_, nullptr, _IOFBF, std::size_t{1} << 20);
  path_ = path;
  write_error_ = 0;
  std::string head;
  for (const auto& c : header(dof)) head += (head.empty() ? "" : ",") + c;
  for (const auto& c : obstacle_columns(moving_obstacles)) head += "," + c;
  head += '\n';
  if (std::fputs(head.c_str(), file_) == EOF && write_error_ == 0) write_error_ = errno;
}

void TraceWriter::put(double v) {
  if (!line_.empty()) line_ += ',';
  append_double(line_, v);
}

void TraceWriter::write(const TraceRow& r) {
  if (!file_) return;
  line_.clear();
  put(r.t);
  for (const Eigen::VectorXd* v : {&r.q, &r.dq, &r.cmd_dq})
    for (Eigen::Index i = 0; i < v->size(); ++i) put((*v)[i]);
  const Eigen::Quaterniond quat(r.tool.linear());
  for (int i = 0; i < 3; ++i) put(r.tool.translation()[i]);
  put(quat.w());
  put(quat.x());
  put(quat.y());
  put(quat.z());
  put(r.s_star);
  put(r.cross_track_m);
  for (int i = 0; i < 3; ++i) put(r.v_ref[i]);
  for (int i = 0; i < 3; ++i) put(r.w_ref[i]);
  put(r.min_clearance_m);
  put(r.controller_us);
  put_obstacles(r);
  line_ += '\n';
  if (std::fwrite(line_.data(), 1, line_.size(), file_) != line_.size() && write_error_ == 0)
    write_error_ = errno;
}

void TraceWriter::put_obstacles(const TraceRow& r) {
  if (r.obstacles.size() != obstacles_)
    throw std::logic_error("trace row with " + std::to_string(r.obstacles.size()) + " obstacle poses, header " +
                           std::to_string(obstacles_));
  for (const Eigen::Isometry3d& pose : r.obstacles) {
    const Eigen::Quaterniond quat(pose.linear());
    for (int i = 0; i < 3; ++i) put(pose.translation()[i]);
    put(quat.w());
    put(quat.x());
    put(quat.y());
    put(quat.z());
  }
}

void TraceWriter::close() {
  if (file_ && std::fclose(file_) != 0 && write_error_ == 0) write_error_ = errno;
  file_ = nullptr;
}

void TraceWriter::finish() {
  close();
  if (write_error_ != 0)
    throw std::runtime_error(path_ + ": cannot write the trace (" + std::strerror(write_error_) +
                             "): it is incomplete");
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
