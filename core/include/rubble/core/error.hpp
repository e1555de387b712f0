// SPDX-License-Identifier: GPL-3.0-or-later
// Error kinds of rubble. The `rubble` command turns an InputError into one line
// on stderr and exit code 2, any other exception into exit code 1.
#pragma once

#include <stdexcept>
#include <string>

namespace rubble {

/// An error with a one-line message and optional detail for --verbose (for
/// example the HDF5 error stack).
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what, std::string detail = {})
      : std::runtime_error(what), detail_(std::move(detail)) {}
  const std::string& detail() const noexcept { return detail_; }

 private:
  std::string detail_;
};

/// The user's input is wrong (command line, configuration, input file): the
/// message says what is wrong and what to change. Exit code 2.
class InputError : public Error {
 public:
  using Error::Error;
};

/// A run failed after its input was accepted (numerical blow-up, I/O failure
/// while writing). Exit code 1.
class RunError : public Error {
 public:
  using Error::Error;
};

}  // namespace rubble
