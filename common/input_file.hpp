#pragma once
// Data files as the toolkit reads them. Every YAML document, CSV table and .mat system goes
// through check_input_file / read_input_file: a missing path, a directory, device, FIFO or socket,
// or a file beyond a stated size is an InputError naming the path, before anything is allocated.
// A recorder lists what was read with a digest of the bytes, so a job that resumes can tell
// whether any file its results depend on has changed since.
#include <cstdint>
#include <string>
#include <vector>

namespace hale {

// No data file of this toolkit comes near this size (the largest shipped one is a few kB; a
// 1000-case journal is a few MB); a larger path is taken as a mistake (/dev/zero, a disk image).
inline constexpr std::uintmax_t kMaxInputFileBytes = 256ULL * 1024 * 1024;

// The path must name a regular file (a symbolic link to one is fine) of at most `max_bytes`.
// Returns its size.
std::uintmax_t check_input_file(const std::string& path,
                                std::uintmax_t max_bytes = kMaxInputFileBytes);

// The whole file, after check_input_file; a read error is an InputError. The read is recorded.
std::string read_input_file(const std::string& path, std::uintmax_t max_bytes = kMaxInputFileBytes);

// 64-bit FNV-1a of the bytes as 16 hex digits: identifies content, not a cryptographic hash.
std::string content_digest(const std::string& bytes);

// Notes that `path` with these bytes was read (for readers that open files themselves, as matio).
void record_input_file(const std::string& path, const std::string& bytes);

struct InputFileRead {
  std::string path;
  std::string digest;  // content_digest of the bytes read
};

// While alive, collects every input file read on the constructing thread (nested recorders all
// see the reads). Worker threads are not recorded: the files a job depends on are read while it
// is set up.
class InputRecorder {
 public:
  InputRecorder();
  ~InputRecorder();
  InputRecorder(const InputRecorder&) = delete;
  InputRecorder& operator=(const InputRecorder&) = delete;
  [[nodiscard]] const std::vector<InputFileRead>& files() const { return files_; }
  void add(InputFileRead read) { files_.push_back(std::move(read)); }

 private:
  std::vector<InputFileRead> files_;
};

}  // namespace hale
