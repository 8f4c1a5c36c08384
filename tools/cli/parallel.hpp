// Independent jobs on several threads: job i runs fn(i) exactly once; the
// results go wherever fn puts them (by index, so the order of completion
// never shows in the output).  A stop request (SIGINT) lets running jobs
// finish and starts no new ones.
#pragma once

#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace levelice::cli {

/// Threads to use for `requested` (0: every core).
inline unsigned job_count(unsigned requested) {
  if (requested > 0) return requested;
  const unsigned n = std::thread::hardware_concurrency();
  return n > 0 ? n : 1;
}

/// Runs fn(0..n-1) on `jobs` threads; `done(count)` is called (under a lock)
/// after each job.  The first exception thrown by a job is rethrown after
/// all threads have joined.  Returns the number of jobs that ran.
std::size_t parallel_for(std::size_t n, unsigned jobs, const std::function<void(std::size_t)>& fn,
                         const std::function<void(std::size_t)>& done = {});

}  // namespace levelice::cli
