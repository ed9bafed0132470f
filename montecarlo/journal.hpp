#pragma once
// The crash-safe record of finished runs: a JSON-lines file, one line per run, appended with one
// write(2). Once written, a line survives the death of the process (kill -9: it is in the kernel's
// page cache); a syncing thread makes it durable against power loss with fdatasync(2) as soon as
// the previous sync returns, so every sync covers all lines written meanwhile (group commit) and
// no run waits for the disk. After a crash only the last line can be incomplete; reading drops it
// and the writer cuts it off before appending. The first line names the campaign's fingerprint, so
// a journal is never resumed by a different campaign, and lists the data files the runs read with
// their digests, so that a refused resume can say which file changed.
#include <nlohmann/json.hpp>

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace hale::mc {

struct JournalContents {
  bool exists = false;
  std::string fingerprint;              // from the header line; empty if none
  nlohmann::json data_files;            // the header's list of data files; null if it has none
  std::vector<nlohmann::json> records;  // complete lines after the header, in file order
  std::uint64_t valid_bytes = 0;        // length up to the end of the last complete line
  bool torn_tail = false;               // an incomplete last line was dropped
};

// Reads a journal. A malformed line that is not the last is an InputError naming file and line.
JournalContents read_journal(const std::string& path);

// Appends records to one journal; safe to call from several threads. Holds an exclusive lock on
// the file (flock) for its lifetime, so two campaigns cannot write the same journal.
class JournalWriter {
 public:
  // Opens or creates `path`: cuts it to `valid_bytes` (dropping a torn tail) and writes the header
  // if the file has none, with `data_files` (data_files_json of the campaign's) unless null.
  JournalWriter(const std::string& path, const std::string& fingerprint, std::uint64_t valid_bytes,
                const nlohmann::ordered_json& data_files = nullptr);
  ~JournalWriter();
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  // Writes one complete line (ending in '\n'); the syncing thread makes it durable.
  void append(const std::string& line);
  // Waits until everything appended is on disk; rethrows a failed write or sync.
  void flush();

 private:
  void write_all(const std::string& text);
  void sync_loop();
  std::string path_;
  int fd_ = -1;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable synced_;
  std::uint64_t written_ = 0;  // lines written
  std::uint64_t durable_ = 0;  // lines covered by a finished fdatasync
  bool closing_ = false;
  std::exception_ptr failure_;
  std::thread syncer_;
};

}  // namespace hale::mc
