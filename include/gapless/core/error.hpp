// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The one error type of gapless and the cold handler every precondition goes through.

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace gapless {

/// Thrown when a caller breaks a documented precondition: bad knots, an unknown marker name,
/// a cutoff above Nyquist. The message names what was wrong (marker, frame, index, value) and
/// what was expected. Data gaps (NaN samples) are never errors.
class invalid_argument : public std::invalid_argument {
public:
  using std::invalid_argument::invalid_argument;
};

namespace detail {

/// The single cold path for failed preconditions. Throws gapless::invalid_argument, or, when
/// the translation unit is built with GAPLESS_NO_EXCEPTIONS, prints the message and aborts.
[[noreturn]] [[gnu::cold]] [[gnu::noinline]] inline void fail(const std::string& message) {
#if defined(GAPLESS_NO_EXCEPTIONS)
  std::fputs("gapless: ", stderr);
  std::fputs(message.c_str(), stderr);
  std::fputc('\n', stderr);
  std::abort();
#else
  throw invalid_argument(message);
#endif
}

/// Builds the message and fails; out of line, so that a check costs its callers one compare
/// and a call they never take (and stays small enough to inline).
template <class MessageBuilder>
[[noreturn]] [[gnu::cold]] [[gnu::noinline]] void fail_with(MessageBuilder& build_message) {
  fail(build_message());
}

/// Checks a precondition; the message is only built when the check fails.
template <class MessageBuilder>
inline void expects(bool condition, MessageBuilder&& build_message) {
  if (!condition) [[unlikely]]
    fail_with(build_message);
}

} // namespace detail
} // namespace gapless
