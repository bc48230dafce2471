#pragma once
// OctoMap reports file I/O ("Reading binary octree type OcTree", "Writing ...") on std::cout /
// std::cerr and with printf-style calls; a grid file read or written by a library call should
// not print. For the scope of one SilenceStreams, std::cout and std::cerr write into a null
// buffer and file descriptors 1 and 2 point at /dev/null (process-wide: keep the scope short).
#include <streambuf>

namespace hnbv::detail {

class SilenceStreams {
 public:
  SilenceStreams();
  ~SilenceStreams();
  SilenceStreams(const SilenceStreams&) = delete;
  SilenceStreams& operator=(const SilenceStreams&) = delete;

 private:
  struct NullBuffer : std::streambuf {
    int overflow(int c) override { return traits_type::not_eof(c); }
  } null_;
  std::streambuf* out_;
  std::streambuf* err_;
  int savedOut_ = -1, savedErr_ = -1;
};

}  // namespace hnbv::detail
