#pragma once
// OctoMap narrates its reads and writes on the standard streams ("Reading
// binary octree type OcTree", "Writing 1058 nodes to output stream...
// done."), partly through std::cerr and partly through C's fprintf(stderr).
// vsnet's commands print only their own lines (scripts parse `vsnet map`'s
// and `vsnet run`'s output), and every failure OctoMap can report is
// reported by vsnet with the file's name, so around each call into OctoMap's
// I/O both the C++ streams and the file descriptors 1 and 2 point at
// /dev/null.

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <sstream>

namespace vsnet {

/// While alive, std::cout, std::cerr, std::clog, stdout and stderr print
/// nothing. Process-wide (file descriptors are): vsnet reads and writes maps
/// while setting up a run, when nothing else prints.
class OctomapQuiet {
 public:
  OctomapQuiet()
      : out_(std::cout.rdbuf(sink_.rdbuf())),
        err_(std::cerr.rdbuf(sink_.rdbuf())),
        log_(std::clog.rdbuf(sink_.rdbuf())) {
    std::fflush(stdout);
    std::fflush(stderr);
    null_ = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null_ < 0) return;  // then OctoMap's chatter shows: harmless
    saved_out_ = ::dup(STDOUT_FILENO);
    saved_err_ = ::dup(STDERR_FILENO);
    if (saved_out_ >= 0) ::dup2(null_, STDOUT_FILENO);
    if (saved_err_ >= 0) ::dup2(null_, STDERR_FILENO);
  }
  ~OctomapQuiet() {
    std::fflush(stdout);
    std::fflush(stderr);
    if (saved_out_ >= 0) {
      ::dup2(saved_out_, STDOUT_FILENO);
      ::close(saved_out_);
    }
    if (saved_err_ >= 0) {
      ::dup2(saved_err_, STDERR_FILENO);
      ::close(saved_err_);
    }
    if (null_ >= 0) ::close(null_);
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
    std::clog.rdbuf(log_);
  }
  OctomapQuiet(const OctomapQuiet&) = delete;
  OctomapQuiet& operator=(const OctomapQuiet&) = delete;

 private:
  std::ostringstream sink_;  // declared first: the stream buffers swap into it
  std::streambuf* out_;
  std::streambuf* err_;
  std::streambuf* log_;
  int null_ = -1, saved_out_ = -1, saved_err_ = -1;
};

}  // namespace vsnet
