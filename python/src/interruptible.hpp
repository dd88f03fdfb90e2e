#pragma once
// A long library call from Python (matrices, k-NN): between tiles (at most every
// 0.1 s, from the calling thread) pending signals are handled and the Python
// progress callback, if any, is called with the GIL taken; a Ctrl-C or the
// callback's exception stops the library's loop at once (Stop) and is raised
// when it has returned. Without a callback Ctrl-C still stops it.
#include <pybind11/pybind11.h>

#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <utility>

namespace posegeo::python {

class Interruptible {
 public:
  explicit Interruptible(std::optional<pybind11::function> progress) : callback_(std::move(progress)) {}
  Interruptible(const Interruptible&) = delete;
  Interruptible& operator=(const Interruptible&) = delete;

  // The library's progress hook; its copies (inside the library) hold only `this`.
  std::function<void(std::size_t, std::size_t)> hook() {
    return [this](std::size_t done, std::size_t total) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) {
        pybind11::gil_scoped_acquire gil;
        try {
          if (PyErr_CheckSignals() != 0) throw pybind11::error_already_set();
          if (callback_) (*callback_)(done, total);
        } catch (...) {
          error_ = std::current_exception();
        }
      }
      if (error_) throw Stop{};  // (the GIL is released again here)
    };
  }

  // Runs `compute` (which passes hook() to the library) without the GIL; raises what stopped it.
  template <class F>
  auto run(F&& compute) {
    decltype(compute()) result;
    {
      pybind11::gil_scoped_release release;
      try {
        result = compute();
      } catch (const Stop&) {
      }
    }
    if (error_) std::rethrow_exception(error_);
    return result;
  }

 private:
  struct Stop {};
  std::optional<pybind11::function> callback_;  // owned here, touched only with the GIL
  std::exception_ptr error_;
  std::mutex mutex_;
};

}  // namespace posegeo::python
