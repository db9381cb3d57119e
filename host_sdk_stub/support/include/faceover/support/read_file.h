// faceover/support/read_file.h — read a whole file, the counterpart of write_file_atomic.
//
// The loaders that also parse from memory (actor profiles, avatar packages) take their
// file reader as a function; this is the disk one they share.
//
// Threading: a free function, safe to call concurrently.
// Errors: none thrown; a file that cannot be opened or read gives nullopt (it does not
// tell a directory from a file: callers check what they read), and the caller
// names the file and the field in its own error.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace faceover {

/// The bytes of `path`, or nullopt when it cannot be opened or read.
std::optional<std::string> read_file_bytes(const std::filesystem::path& path);

}  // namespace faceover
