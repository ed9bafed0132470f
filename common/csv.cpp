#include "common/csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <unistd.h>

#include "common/error.hpp"
#include "common/input_file.hpp"

namespace hale {
namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    cells.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
  }
  return cells;
}
}  // namespace

int CsvTable::column(const std::string& name, const std::string& file) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  std::string list;
  for (const auto& c : columns) list += (list.empty() ? "" : ", ") + c;
  throw InputError(file, name, "<missing column>",
                   "a column named '" + name + "' (have: " + list + ")");
}

bool CsvTable::has(const std::string& name) const {
  for (const auto& c : columns)
    if (c == name) return true;
  return false;
}

Eigen::VectorXd CsvTable::col(const std::string& name, const std::string& file) const {
  return values.col(column(name, file));
}

Eigen::VectorXd CsvTable::col_in(const std::string& name, const std::string& file, double lo,
                                 double hi) const {
  Eigen::VectorXd c = col(name, file);
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    if (c(i) >= lo && c(i) <= hi) continue;
    std::ostringstream got, range;
    got << c(i);
    range << "values in [" << lo << ", " << hi << "] (data row " << i + 1 << ")";
    throw InputError(file, name, got.str(), range.str());
  }
  return c;
}

void CsvTable::allow_only(const std::string& file,
                          std::initializer_list<std::string_view> names) const {
  std::string list;
  for (const auto n : names) list += (list.empty() ? "" : ", ") + std::string(n);
  for (const auto& c : columns) {
    bool known = false;
    for (const auto n : names) known = known || c == n;
    if (!known) throw InputError(file, c, "<unknown column>", "columns among: " + list);
  }
}

CsvTable read_csv(const std::string& path) {
  std::istringstream in(read_input_file(path));
  CsvTable table;
  std::vector<std::vector<double>> rows;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    auto cells = split(line);
    if (table.columns.empty()) {
      table.columns = cells;
      continue;
    }
    if (cells.size() != table.columns.size())
      throw InputError(path, "row", std::to_string(cells.size()) + " cells",
                       std::to_string(table.columns.size()) + " cells as in the header", line_no);
    std::vector<double> row;
    row.reserve(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      char* end = nullptr;
      const double v = std::strtod(cells[i].c_str(), &end);
      if (cells[i].empty() || end == nullptr || *end != '\0' || !std::isfinite(v))
        throw InputError(path, table.columns[i], cells[i], "a finite number", line_no);
      row.push_back(v);
    }
    rows.push_back(std::move(row));
  }
  if (table.columns.empty()) throw InputError(path + ": no header row");
  table.values.resize(static_cast<Eigen::Index>(rows.size()),
                      static_cast<Eigen::Index>(table.columns.size()));
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < rows[r].size(); ++c)
      table.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
  return table;
}

namespace {
// One line of `count` cells separated by commas; write_cell(i) writes cell i.
template <class WriteCell>
void write_line(std::ostream& out, std::size_t count, WriteCell write_cell) {
  for (std::size_t i = 0; i < count; ++i) {
    if (i > 0) out << ',';
    write_cell(i);
  }
  out << '\n';
}
}  // namespace

void write_csv_row(std::ostream& out, const std::vector<std::string>& cells) {
  write_line(out, cells.size(), [&](std::size_t i) { out << cells[i]; });
}

void write_csv(std::ostream& out, const std::vector<std::string>& columns,
               const Eigen::MatrixXd& values) {
  write_csv_row(out, columns);
  out << std::setprecision(17);
  for (Eigen::Index r = 0; r < values.rows(); ++r) {
    write_line(out, static_cast<std::size_t>(values.cols()),
               [&](std::size_t c) { out << values(r, static_cast<Eigen::Index>(c)); });
  }
}

void check_output_file(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) throw InputError("output path", "", "", "a file path (it is empty)");
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (ec || !fs::exists(st) || fs::is_regular_file(st))
    return;  // absent (or unreadable: open fails)
  const char* kind = fs::is_directory(st)                                 ? "a directory"
                     : fs::is_symlink(st)                                 ? "a symbolic link"
                     : fs::is_fifo(st)                                    ? "a FIFO"
                     : fs::is_socket(st)                                  ? "a socket"
                     : fs::is_block_file(st) || fs::is_character_file(st) ? "a device"
                                                                          : "not a regular file";
  throw InputError(path, "output", kind, "an output path that is absent or a regular file");
}

void prepare_output_folder(const std::string& dir, const std::string& option) {
  namespace fs = std::filesystem;
  if (dir.empty()) throw InputError(option, "", "", "an output folder path (it is empty)");
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw InputError(option, "", dir, "an output folder (the path exists and is not a folder)");
  fs::create_directories(dir, ec);
  if (ec)
    throw InputError(option, "", dir, "an output folder that can be made (" + ec.message() + ")");
}

void check_output_file_option(const std::string& path, const std::string& option) {
  namespace fs = std::filesystem;
  if (path.empty()) throw InputError(option, "", "", "an output file path (it is empty)");
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw InputError(option, "", path,
                     "a file in an existing folder (" + parent.string() + " is not one)");
  try {
    check_output_file(path);
  } catch (const InputError& e) {
    throw InputError(option, "", path, std::string("an output file: ") + e.what());
  }
}

TemporaryOutput::TemporaryOutput(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp") {
  check_output_file(path_);
  check_output_file(tmp_);
}

TemporaryOutput::~TemporaryOutput() {
  if (!committed_) ::unlink(tmp_.c_str());
}

void TemporaryOutput::commit() {
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw InputError(path_ + ": cannot replace the file (" + std::string(std::strerror(errno)) +
                     ")");
  committed_ = true;
}

void write_text_file(const std::string& path, const std::string& text) {
  // Write a temporary file, sync it to disk, then rename: after a crash or power loss the file is
  // either the old one or the complete new one.
  TemporaryOutput out(path);
  const int fd =
      ::open(out.tmp().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError(path + ": cannot write file (" + std::string(std::strerror(errno)) + ")");
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n <= 0) {
      ::close(fd);
      throw InputError(path + ": write failed");
    }
    done += static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (!synced) throw InputError(path + ": could not sync the file to disk");
  out.commit();
}

void write_csv_file(const std::string& path, const std::vector<std::string>& columns,
                    const Eigen::MatrixXd& values) {
  std::ostringstream s;
  write_csv(s, columns, values);
  write_text_file(path, s.str());
}

}  // namespace hale
