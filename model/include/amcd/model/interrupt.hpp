/// \file
/// Cooperative interruption of long work (a Python caller's Ctrl-C, a signal handler): a
/// process-wide flag that simulate(), the Campbell sweep and the studies check as they go.
/// A run that sees it stops and throws Interrupted; loops that catch a failed candidate
/// (tuning, fitting) see every further run fail at once, so they end quickly too. The
/// caller discards what such a call returns.
#pragma once

#include <stdexcept>

namespace amcd {

/// Thrown by work that saw an interrupt request (check_interrupt); what() is "interrupted".
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}  ///< the exception with the message "interrupted"
};

/// Asks running work to stop (async-signal-safe: one relaxed atomic store).
void request_interrupt() noexcept;
/// Clears the request (before starting new work).
void clear_interrupt() noexcept;
/// True while a stop is requested (request_interrupt since the last clear_interrupt).
bool interrupt_requested() noexcept;
/// Throws Interrupted if a stop was requested.
inline void check_interrupt() {
  if (interrupt_requested()) throw Interrupted();
}

}  // namespace amcd
