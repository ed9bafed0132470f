#pragma once
// Numeric CSV tables with a header row of column names; units are part of the names
// ("time_s", "altitude_m", "elevator_deg"). Lines starting with '#' are comments.
#include <Eigen/Core>

#include <initializer_list>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace hale {

struct CsvTable {
  std::vector<std::string> columns;
  Eigen::MatrixXd values;  // rows x columns

  // Index of a column; an InputError naming `file` if it is absent.
  [[nodiscard]] int column(const std::string& name, const std::string& file) const;
  [[nodiscard]] bool has(const std::string& name) const;
  [[nodiscard]] Eigen::VectorXd col(const std::string& name, const std::string& file) const;
  // A column whose every value lies in [lo, hi]; a value outside is an InputError naming the
  // file, column, row and range.
  [[nodiscard]] Eigen::VectorXd col_in(const std::string& name, const std::string& file, double lo,
                                       double hi) const;
  // Every column must be one of these: an extra or misspelled column is an InputError (it would
  // otherwise be ignored silently).
  void allow_only(const std::string& file, std::initializer_list<std::string_view> names) const;
};

// Reads a table; unreadable file, ragged rows or non-numeric cells are InputErrors with the line.
CsvTable read_csv(const std::string& path);

// Writes one line of cells that are text already, separated by commas: a header row, or a row of
// a table whose cells have a format of their own.
void write_csv_row(std::ostream& out, const std::vector<std::string>& cells);

// Writes a table with full double precision (round-trips exactly).
void write_csv(std::ostream& out, const std::vector<std::string>& columns,
               const Eigen::MatrixXd& values);

// An output path must be absent or a regular file: a directory, device, FIFO, socket or symbolic
// link there is an InputError (writing through the temporary file and renaming it would replace
// a device node or a folder's entry, or follow a link elsewhere).
void check_output_file(const std::string& path);

// A verb's output folder, made ready before any computation: `option` names it in errors. Empty,
// an existing path that is not a folder, or a folder that cannot be made is an InputError.
void prepare_output_folder(const std::string& dir, const std::string& option);

// An output file given on the command line, checked before any computation: its folder must
// exist, and the path itself pass check_output_file.
void check_output_file_option(const std::string& path, const std::string& option);

// Removes `tmp` unless commit() renamed it onto `path`: a failed write leaves no PATH.tmp.
class TemporaryOutput {
 public:
  explicit TemporaryOutput(std::string path);  // checks `path` (check_output_file) and `tmp`
  ~TemporaryOutput();
  TemporaryOutput(const TemporaryOutput&) = delete;
  TemporaryOutput& operator=(const TemporaryOutput&) = delete;
  [[nodiscard]] const std::string& tmp() const { return tmp_; }
  void commit();  // renames tmp onto path (InputError naming path on failure)

 private:
  std::string path_, tmp_;
  bool committed_ = false;
};

// Writes to `path` through a temporary file renamed into place, so no half-written file remains.
void write_csv_file(const std::string& path, const std::vector<std::string>& columns,
                    const Eigen::MatrixXd& values);

// Writes text to `path` atomically (temporary file, then rename).
void write_text_file(const std::string& path, const std::string& text);

}  // namespace hale
