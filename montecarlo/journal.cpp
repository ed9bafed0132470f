#include "montecarlo/journal.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <sys/file.h>
#include <unistd.h>

#include "common/csv.hpp"
#include "common/error.hpp"

namespace hale::mc {
namespace {

constexpr const char* kHeaderKey = "hale_mc_journal";

std::string system_error(const std::string& path, const std::string& what) {
  return path + ": " + what + ": " + std::strerror(errno);
}

}  // namespace

JournalContents read_journal(const std::string& path) {
  JournalContents out;
  std::ifstream in(path, std::ios::binary);
  if (!in) return out;
  out.exists = true;
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();

  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    ++line_no;
    if (end == std::string::npos) {  // no newline: the write was cut short
      out.torn_tail = true;
      break;
    }
    const std::string line = text.substr(pos, end - pos);
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      if (end + 1 == text.size()) {  // a garbled last line (block written but not its data)
        out.torn_tail = true;
        break;
      }
      throw InputError(path, "line " + std::to_string(line_no), line.substr(0, 40),
                       "a complete JSON record (the journal is damaged before its last line)");
    }
    if (line_no == 1 && j.contains(kHeaderKey)) {
      out.fingerprint = j.value("fingerprint", std::string());
      if (j.contains("data_files")) out.data_files = j["data_files"];
    } else if (line_no == 1) {
      throw InputError(path, "line 1", line.substr(0, 40), "a campaign journal header");
    } else {
      out.records.push_back(std::move(j));
    }
    pos = end + 1;
    out.valid_bytes = pos;
  }
  return out;
}

JournalWriter::JournalWriter(const std::string& path, const std::string& fingerprint,
                             std::uint64_t valid_bytes, const nlohmann::ordered_json& data_files)
    : path_(path) {
  // Never through a link or onto a device: a dangling link would create its target elsewhere, and
  // a resume would truncate it.
  check_output_file(path);
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0) throw InputError(system_error(path, "cannot open journal"));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw InputError(path + ": another campaign is writing this journal (choose another --out)");
  }
  if (::ftruncate(fd_, static_cast<off_t>(valid_bytes)) != 0 || ::lseek(fd_, 0, SEEK_END) < 0) {
    ::close(fd_);
    throw InputError(system_error(path, "cannot prepare journal"));
  }
  if (valid_bytes == 0) {
    nlohmann::ordered_json header;
    header[kHeaderKey] = 1;
    header["fingerprint"] = fingerprint;
    if (!data_files.is_null()) header["data_files"] = data_files;
    try {
      write_all(header.dump() + "\n");
    } catch (...) {
      ::close(fd_);
      throw;
    }
    written_ = 1;
  }
  syncer_ = std::thread([this] { sync_loop(); });
}

JournalWriter::~JournalWriter() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  wake_.notify_all();
  syncer_.join();  // the loop syncs what is left before it ends
  ::close(fd_);    // also releases the lock
}

void JournalWriter::write_all(const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw InputError(system_error(path_, "cannot write journal"));
    done += static_cast<std::size_t>(n);
  }
}

void JournalWriter::append(const std::string& line) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (failure_) std::rethrow_exception(failure_);
    write_all(line);
    ++written_;
  }
  wake_.notify_one();
}

void JournalWriter::flush() {
  std::unique_lock<std::mutex> lock(mutex_);
  synced_.wait(lock, [this] { return durable_ == written_ || failure_; });
  if (failure_) std::rethrow_exception(failure_);
}

void JournalWriter::sync_loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return closing_ || written_ > durable_; });
    if (written_ == durable_) return;  // closing, and everything is on disk
    const std::uint64_t target = written_;
    lock.unlock();
    const bool ok = ::fdatasync(fd_) == 0;
    lock.lock();
    if (!ok) {
      failure_ = std::make_exception_ptr(InputError(system_error(path_, "cannot sync journal")));
      durable_ = written_;  // nobody waits for a sync that failed
      synced_.notify_all();
      return;
    }
    durable_ = target;
    synced_.notify_all();
  }
}

}  // namespace hale::mc
