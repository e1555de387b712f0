// SPDX-License-Identifier: GPL-3.0-or-later
// Error kinds of rubble. The `rubble` command turns an InputError into one line
// on stderr and exit code 2, any other exception into exit code 1.
#pragma once

#include <stdexcept>
#include <string>

namespace rubble {

/// The user's input is wrong (command line, configuration, input file): the
/// message says what is wrong and what to change. Exit code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what, std::string detail = {})
      : std::runtime_error(what), detail_(std::move(detail)) {}
  /// Extra context shown with --verbose (for example the HDF5 error stack).
  const std::string& detail() const noexcept { return detail_; }

 private:
  std::string detail_;
};

/// A run failed after its input was accepted (numerical blow-up, I/O failure
/// while writing). Exit code 1.
class RunError : public std::runtime_error {
 public:
  explicit RunError(const std::string& what, std::string detail = {})
      : std::runtime_error(what), detail_(std::move(detail)) {}
  const std::string& detail() const noexcept { return detail_; }

 private:
  std::string detail_;
};

}  // namespace rubble
