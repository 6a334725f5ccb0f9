#include "vsnet/world/obstacle.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <octomap/OcTree.h>

#include "vsnet/world/octomap_quiet.h"

namespace vsnet {
namespace {

constexpr std::string_view kBinaryHeader = "# Octomap OcTree binary file";
constexpr std::size_t kMaxHeaderLines = 1000;

std::string format_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// Header text as a message may show it: control and non-ASCII bytes as \xNN.
std::string printable(const std::string& text) {
  std::string out;
  for (unsigned char c : text) {
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out;
}

[[noreturn]] void corrupt(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": not a valid binary OctoMap (.bt) file: " + what);
}

struct BtHeader {
  std::string id;
  std::uint64_t size = 0;
  double resolution = 0.0;
  bool has_size = false, has_resolution = false;
  std::size_t data_offset = 0;  // first byte of the tree data
};

// The text header, line by line up to `data` (OctoMap's own layout).
BtHeader read_header(const std::string& bytes, const std::string& path) {
  BtHeader h;
  std::size_t at = 0;
  for (std::size_t line_no = 1; line_no <= kMaxHeaderLines; ++line_no) {
    const std::size_t end = bytes.find('\n', at);
    if (end == std::string::npos) corrupt(path, "the header has no 'data' line");
    std::string line = bytes.substr(at, end - at);
    at = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // OctoMap reads the header with operator>>, which a NUL or another
    // control byte inside a value stops short: refuse those outright
    for (unsigned char c : line)
      if (c < 0x20 && c != '\t')
        corrupt(path, "header line " + std::to_string(line_no) + " has a control character");
    if (line_no == 1) {
      if (line.rfind(kBinaryHeader, 0) != 0)
        corrupt(path, "the first line is not \"" + std::string(kBinaryHeader) + "\"");
      continue;
    }
    std::istringstream fields(line);
    std::string token;
    if (!(fields >> token) || token[0] == '#') continue;
    if (token == "data") {
      h.data_offset = at;
      if (!h.has_size || !h.has_resolution || h.id.empty())
        corrupt(path, "the header lacks id, size or res");
      return h;
    }
    std::string value, rest;
    if (!(fields >> value) || (fields >> rest))
      corrupt(path, "header line " + std::to_string(line_no) + ": expected '" + printable(token) + " VALUE'");
    if (token == "id") {
      h.id = value;
    } else if (token == "size") {
      if (value.find_first_not_of("0123456789") != std::string::npos || value.size() > 12)
        corrupt(path, "header line " + std::to_string(line_no) + ": size '" + printable(value) + "' is not a count");
      h.size = std::stoull(value);
      h.has_size = true;
    } else if (token == "res") {
      // from_chars, not strtod: no hex floats, no locale, as operator>> reads it
      const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), h.resolution);
      if (ec != std::errc() || end != value.data() + value.size() || !std::isfinite(h.resolution))
        corrupt(path, "header line " + std::to_string(line_no) + ": res '" + printable(value) + "' is not a number");
      h.has_resolution = true;
    } else {
      corrupt(path, "header line " + std::to_string(line_no) + ": unknown field '" + printable(token) + "'");
    }
  }
  corrupt(path, "the header runs over " + std::to_string(kMaxHeaderLines) + " lines");
}

}  // namespace

OctomapSummary check_octomap_bytes(const std::string& bytes, const std::string& path) {
  const BtHeader h = read_header(bytes, path);
  if (h.id != "OcTree") corrupt(path, "id '" + printable(h.id) + "' is not OcTree (the only tree vsnet reads)");
  if (!(h.resolution >= kMinOctomapResolution && h.resolution <= kMaxOctomapResolution))
    corrupt(path, "res " + format_number(h.resolution) + " m is outside [" +
                      format_number(kMinOctomapResolution) + ", " + format_number(kMaxOctomapResolution) + "] m");
  if (h.size == 0) corrupt(path, "size 0: the file holds no tree (the obstacle would vanish)");
  if (h.size > kMaxOctomapNodes)
    corrupt(path, "size " + std::to_string(h.size) + " is over the limit of " +
                      std::to_string(kMaxOctomapNodes) + " nodes");

  // Each inner node is two bytes, 2 bits per child (bit 2i, bit 2i+1):
  // (1, 0) a free leaf, (0, 1) an occupied leaf, (1, 1) an inner node whose
  // bytes follow, depth first, (0, 0) no child. The walk keeps, per
  // level, how many inner children are still to be read.
  OctomapSummary summary;
  summary.resolution = h.resolution;
  summary.nodes = 1;  // the root
  std::vector<int> pending;  // inner children left to read, per open level
  std::size_t at = h.data_offset;
  do {
    if (at + 2 > bytes.size())
      corrupt(path, "the tree data ends early (truncated at byte " + std::to_string(bytes.size()) + ")");
    if (static_cast<int>(pending.size()) >= kOctomapTreeDepth)
      corrupt(path, "the tree is deeper than " + std::to_string(kOctomapTreeDepth) + " levels");
    const unsigned bits = static_cast<unsigned char>(bytes[at]) | static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 1])) << 8;
    at += 2;
    int inner = 0;
    for (int child = 0; child < 8; ++child) {
      const unsigned code = (bits >> (2 * child)) & 3u;  // 1 free, 2 occupied, 3 inner
      if (code == 0) continue;
      ++summary.nodes;
      if (code == 2) ++summary.occupied_leaves;
      if (code == 3) ++inner;
    }
    if (summary.nodes > h.size)
      corrupt(path, "the tree has more nodes than its header's size " + std::to_string(h.size));
    pending.push_back(inner);
    // close every level whose inner children have all been read
    while (!pending.empty() && pending.back() == 0) {
      pending.pop_back();
      if (!pending.empty()) --pending.back();
    }
  } while (!pending.empty());
  if (at != bytes.size())
    corrupt(path, std::to_string(bytes.size() - at) + " bytes follow the tree data");
  if (summary.nodes != h.size)
    corrupt(path, "the tree has " + std::to_string(summary.nodes) + " nodes, its header says size " +
                      std::to_string(h.size));
  if (summary.occupied_leaves == 0)
    corrupt(path, "no occupied voxel (the obstacle would be empty)");
  if (summary.occupied_leaves > kMaxOctomapOccupied)
    corrupt(path, std::to_string(summary.occupied_leaves) + " occupied voxels, over the limit of " +
                      std::to_string(kMaxOctomapOccupied));
  return summary;
}

std::vector<Shape> load_octomap_boxes(const std::string& bt_path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(bt_path, ec))
    throw std::runtime_error(bt_path + ": cannot open the OctoMap file");
  const std::uintmax_t file_bytes = std::filesystem::file_size(bt_path, ec);
  if (ec || file_bytes > kMaxOctomapBytes)
    throw std::runtime_error(bt_path + ": expected an OctoMap file of at most " +
                             std::to_string(kMaxOctomapBytes) + " bytes, got " +
                             (ec ? std::string("an unreadable size") : std::to_string(file_bytes)));
  std::ifstream file(bt_path, std::ios::binary);
  if (!file) throw std::runtime_error(bt_path + ": cannot open the OctoMap file");
  std::ostringstream read;
  read << file.rdbuf();
  const std::string bytes = std::move(read).str();
  const OctomapSummary summary = check_octomap_bytes(bytes, bt_path);

  // readBinary wants to know the resolution first; it is replaced by the header's
  auto tree = std::make_unique<octomap::OcTree>(summary.resolution);
  std::istringstream in(bytes);
  bool tree_read = false;
  {
    // the bytes are checked already, so what OctoMap narrates is noise
    const OctomapQuiet quiet;
    tree_read = tree->readBinary(in);
  }
  if (!tree_read) throw std::runtime_error(bt_path + ": not a valid binary OctoMap (.bt) file");
  std::vector<Shape> boxes;
  boxes.reserve(summary.occupied_leaves);
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    if (!tree->isNodeOccupied(*it)) continue;
    const double size = it.getSize();  // [m] leaf edge
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(it.getX(), it.getY(), it.getZ());
    boxes.push_back(Shape::box(Eigen::Vector3d::Constant(size), pose));
  }
  if (boxes.size() != summary.occupied_leaves)
    throw std::runtime_error(bt_path + ": OctoMap read " + std::to_string(boxes.size()) +
                             " occupied voxels where the file has " +
                             std::to_string(summary.occupied_leaves));
  return boxes;
}

}  // namespace vsnet
