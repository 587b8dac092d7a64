// Long library calls from Python: the work runs on its own thread while the calling thread
// waits with the GIL released, waking every 50 ms to take the GIL and run Python's signal
// handlers (PyErr_CheckSignals). On a pending signal (Ctrl-C) it asks the work to stop
// (amcd::request_interrupt), joins it, clears the request and raises the handler's exception
// (KeyboardInterrupt); the interrupted work's partial result is discarded. An exception
// thrown by the work is rethrown on the calling thread, where the module's translators turn
// it into ValueError or RuntimeError.
// The interrupt flag is process-wide: concurrent calls from several Python threads stop together.
#pragma once

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <type_traits>
#include <utility>

#include <pybind11/pybind11.h>

#include "amcd/model/interrupt.hpp"

namespace amcd::python {

template <class Work>
auto run_interruptible(Work&& work) -> std::invoke_result_t<Work&> {
  namespace py = pybind11;
  using Result = std::invoke_result_t<Work&>;
  std::optional<Result> result;
  std::exception_ptr failure;
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  PyObject *signal_type = nullptr, *signal_value = nullptr, *signal_traceback = nullptr;

  amcd::clear_interrupt();
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        result.emplace(work());
      } catch (...) {
        failure = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex);
      done = true;
      finished.notify_one();
    });
    bool stopping = false;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex);
        if (finished.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) break;
      }
      if (stopping) continue;
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        // Keep the handler's exception aside (no Python call may run with it pending).
        PyErr_Fetch(&signal_type, &signal_value, &signal_traceback);
        amcd::request_interrupt();
        stopping = true;
      }
    }
    worker.join();
  }
  amcd::clear_interrupt();
  if (signal_type) {
    PyErr_Restore(signal_type, signal_value, signal_traceback);
    throw py::error_already_set();
  }
  if (failure) std::rethrow_exception(failure);
  return std::move(*result);
}

}  // namespace amcd::python
