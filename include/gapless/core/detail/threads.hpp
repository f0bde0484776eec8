// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The one way the library runs work on several threads.

#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace gapless::detail {

/// Runs `work(0)` … `work(count − 1)`, `work(0)` on the calling thread and the others on their
/// own, joins them, and rethrows the first exception any of them threw (by part number). One
/// part runs inline, without a thread.
template <class Work>
void run_parts(std::ptrdiff_t count, const Work& work) {
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(count > 0 ? count : 0));
  const auto part = [&](std::ptrdiff_t p) {
    try {
      work(p);
    } catch (...) {
      errors[static_cast<std::size_t>(p)] = std::current_exception();
    }
  };
  {
    std::vector<std::jthread> pool;
    for (std::ptrdiff_t p = 1; p < count; ++p) pool.emplace_back(part, p);
    if (count > 0) part(0);
  } // the jthreads join here
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

} // namespace gapless::detail
