#include "humanoid_nbv/grid/silence_streams.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>

namespace hnbv::detail {

SilenceStreams::SilenceStreams() : out_(std::cout.rdbuf(&null_)), err_(std::cerr.rdbuf(&null_)) {
  std::fflush(stdout);
  std::fflush(stderr);
  savedOut_ = ::dup(1);
  savedErr_ = ::dup(2);
  const int devNull = ::open("/dev/null", O_WRONLY);
  if (devNull >= 0) {
    ::dup2(devNull, 1);
    ::dup2(devNull, 2);
    ::close(devNull);
  }
}

SilenceStreams::~SilenceStreams() {
  std::cout.rdbuf(out_);
  std::cerr.rdbuf(err_);
  std::fflush(stdout);
  std::fflush(stderr);
  if (savedOut_ >= 0) {
    ::dup2(savedOut_, 1);
    ::close(savedOut_);
  }
  if (savedErr_ >= 0) {
    ::dup2(savedErr_, 2);
    ::close(savedErr_);
  }
}

}  // namespace hnbv::detail
