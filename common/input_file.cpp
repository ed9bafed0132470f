#include "common/input_file.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.hpp"

namespace hale {
namespace {

namespace fs = std::filesystem;

thread_local std::vector<InputRecorder*> active_recorders;

std::string kind_of(fs::file_type type) {
  switch (type) {
    case fs::file_type::directory:
      return "a folder";
    case fs::file_type::block:
    case fs::file_type::character:
      return "a device";
    case fs::file_type::fifo:
      return "a FIFO";
    case fs::file_type::socket:
      return "a socket";
    default:
      return "not a regular file";
  }
}

}  // namespace

std::uintmax_t check_input_file(const std::string& path, std::uintmax_t max_bytes) {
  if (path.empty())
    throw InputError("<empty path>: cannot open file (an input file path is empty)");
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || status.type() == fs::file_type::not_found)
    throw InputError(path + ": cannot open file (no such file)");
  if (status.type() != fs::file_type::regular)
    throw InputError(path, "", kind_of(status.type()), "a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path + ": cannot read the file size (" + ec.message() + ")");
  if (size > max_bytes)
    throw InputError(path, "", std::to_string(size) + " bytes",
                     "an input file of at most " + std::to_string(max_bytes) + " bytes");
  return size;
}

std::string read_input_file(const std::string& path, std::uintmax_t max_bytes) {
  const std::uintmax_t size = check_input_file(path, max_bytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file (permission denied?)");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(in.gcount()) != size)
    throw InputError(path + ": cannot read the file (it changed while being read?)");
  record_input_file(path, bytes);
  return bytes;
}

std::string content_digest(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const unsigned char ch : bytes) {
    h ^= ch;
    h *= 0x100000001b3ULL;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

void record_input_file(const std::string& path, const std::string& bytes) {
  if (active_recorders.empty()) return;
  std::error_code ec;
  const fs::path absolute = fs::weakly_canonical(fs::absolute(path), ec);
  const InputFileRead read{ec ? path : absolute.string(), content_digest(bytes)};
  for (InputRecorder* r : active_recorders) r->add(read);
}

InputRecorder::InputRecorder() { active_recorders.push_back(this); }

InputRecorder::~InputRecorder() {
  active_recorders.erase(std::remove(active_recorders.begin(), active_recorders.end(), this),
                         active_recorders.end());
}

}  // namespace hale
