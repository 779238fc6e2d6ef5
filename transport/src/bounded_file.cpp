#include "tacit/transport/bounded_file.hpp"

#include <filesystem>
#include <fstream>

namespace tacit {

std::string read_bounded_file(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw BoundedFileError("not a regular file (a directory or a device?)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BoundedFileError("cannot open the file");
  std::string text;
  char chunk[4096];
  while (text.size() <= max_bytes && in) {
    in.read(chunk, static_cast<std::streamsize>(sizeof chunk));
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw BoundedFileError("cannot read the file");
  if (text.size() > max_bytes)
    throw BoundedFileError("larger than " + std::to_string(max_bytes) + " bytes");
  return text;
}

}  // namespace tacit
