// Reading a whole scene or mesh file (obj_loader.h, read_text_file).
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

#include "scene/huge_pages.h"
#include "scene/obj_loader.h"

namespace phong {

std::FILE* open_text_file(const std::filesystem::path& path, std::uintmax_t& size, std::string& reason) {
  std::error_code status;
  const std::filesystem::file_status st = std::filesystem::status(path, status);
  if (std::filesystem::is_directory(st)) {
    reason = std::generic_category().message(EISDIR);
    return nullptr;
  }
  // A device, FIFO or socket ("/dev/zero", a named pipe) could block or never end: only
  // regular files are read, and only up to max_text_file_bytes, checked before reading.
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) {
    reason = "not a regular file";
    return nullptr;
  }
  size = 0;  // as far as known before reading
  if (std::filesystem::exists(st)) {
    size = std::filesystem::file_size(path, status);
    if (status) size = 0;
    if (size > max_text_file_bytes) {
      reason = "file of " + std::to_string(size) + " bytes is too large (limit " +
               std::to_string(max_text_file_bytes) + " bytes)";
      return nullptr;
    }
  }
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) reason = std::generic_category().message(errno);
  return file;
}

bool read_text_file(const std::filesystem::path& path, std::string& text, std::string& reason) {
  std::uintmax_t size = 0;
  std::FILE* file = open_text_file(path, size, reason);
  if (!file) return false;
  // Read at once into a buffer of the file's size (advised as huge pages before it is
  // written), then in chunks whatever a file that grew since, or of unknown size, still has.
  text.clear();
  text.shrink_to_fit();
  text.reserve(static_cast<std::size_t>(size));
  advise_huge_pages(text.data(), text.capacity());
  text.resize(static_cast<std::size_t>(size));
  text.resize(std::fread(text.data(), 1, text.size(), file));
  char chunk[1 << 16];
  std::size_t got = 0;
  while ((got = std::fread(chunk, 1, sizeof chunk, file)) > 0) text.append(chunk, got);
  const bool failed = std::ferror(file) != 0;
  const int code = errno;
  std::fclose(file);
  if (failed) {
    reason = std::generic_category().message(code);
    return false;
  }
  return true;
}

}  // namespace phong
