#pragma once
// run_on_two_threads(n, work): work(i) for i in [0, n) on two threads, each
// taking the next index when it is free (so the first indices start
// first); rethrows the first failure, by index.

#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace cellstress::analysis {

template <class Work>
void run_on_two_threads(std::size_t n, Work work) {
  std::vector<std::exception_ptr> failures(n);
  std::atomic<std::size_t> next{0};
  auto run = [&] {
    for (std::size_t i = next++; i < n; i = next++) try {
        work(i);
      } catch (...) {
        failures[i] = std::current_exception();
      }
  };
  std::thread other(run);
  run();
  other.join();
  for (auto& f : failures)
    if (f) std::rethrow_exception(f);
}

}  // namespace cellstress::analysis
