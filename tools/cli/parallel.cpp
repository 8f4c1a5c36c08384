#include "parallel.hpp"

#include "output.hpp"

namespace levelice::cli {

std::size_t parallel_for(std::size_t n, unsigned jobs, const std::function<void(std::size_t)>& fn,
                         const std::function<void(std::size_t)>& done) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::size_t finished = 0;
  std::mutex m;
  std::exception_ptr error;
  auto worker = [&] {
    while (!failed && !stop_requested()) {
      const std::size_t i = next++;
      if (i >= n) return;
      try {
        fn(i);
      } catch (...) {
        std::lock_guard lock(m);
        if (!error) error = std::current_exception();
        failed = true;
        return;
      }
      std::lock_guard lock(m);
      ++finished;
      if (done) done(finished);
    }
  };
  const unsigned t = std::min<unsigned>(job_count(jobs), static_cast<unsigned>(std::max<std::size_t>(n, 1)));
  std::vector<std::thread> threads;
  for (unsigned k = 1; k < t; ++k) threads.emplace_back(worker);
  worker();
  for (auto& th : threads) th.join();
  if (error) std::rethrow_exception(error);
  return finished;
}

}  // namespace levelice::cli
