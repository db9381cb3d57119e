// faceover/support/error.h — the project's one exception type.
//
// Inside the C++ code, failures are exceptions that say what failed and where: the
// file, the field, the flag or the device. They never cross the plugin boundary
// (plugin/ converts them to VspResult codes); CLIs print what() and exit non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace faceover {

/// A failure with a message meant for the operator, naming the input at fault.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace faceover
