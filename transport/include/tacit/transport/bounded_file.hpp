#pragma once
// Reading a small text file that a user names (a daemon config, a shaper profile): only a regular
// file (symlinks followed) of bounded size. `--config /dev/zero` or a FIFO would otherwise never
// end, and a directory would read as an empty document (the defaults, silently). Here, in the
// lowest library the two loaders share (services and netem both depend on transport).
#include <cstddef>
#include <stdexcept>
#include <string>

namespace tacit {

/// Why read_bounded_file() refused; what() is the reason alone, without the path (the caller's
/// error type adds the path): "not a regular file (a directory or a device?)", "cannot open the
/// file", "cannot read the file", "larger than N bytes".
class BoundedFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The whole content of `path`. Preconditions: none. Throws BoundedFileError when the path
/// names something other than a regular file, cannot be opened or read, or holds more than
/// `max_bytes` bytes (read in 4 KiB chunks up to one byte past the limit, so a large file costs
/// at most max_bytes + 4 KiB of memory and is not read to its end).
std::string read_bounded_file(const std::string& path, std::size_t max_bytes);

}  // namespace tacit
