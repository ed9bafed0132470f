#pragma once
// MATLAB v5 .mat files (read and written with matio) holding named double arrays of rank 2 or 3
// and string lists (channel names). Files written here open in MATLAB (load) and SciPy
// (scipy.io.loadmat): doubles are stored uncompressed as column-major arrays, string lists as
// 1-by-n cell arrays of char row vectors (MATLAB cellstr).
#include <Eigen/Core>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace hale {

// A real double array in MATLAB's column-major layout; dims has 2 or 3 entries.
struct MatArray {
  std::vector<std::size_t> dims;
  std::vector<double> values;

  [[nodiscard]] std::size_t rows() const { return dims.empty() ? 0 : dims[0]; }
  [[nodiscard]] std::size_t cols() const { return dims.size() < 2 ? 1 : dims[1]; }
  // Number of pages (third dimension); 1 for a 2-D array.
  [[nodiscard]] std::size_t pages() const { return dims.size() < 3 ? 1 : dims[2]; }
  // Page k as a matrix (k = 0 for a 2-D array).
  [[nodiscard]] Eigen::MatrixXd page(std::size_t k) const;
  // All entries as a vector (for vectors stored as 1-by-n or n-by-1).
  [[nodiscard]] Eigen::VectorXd flat() const;

  static MatArray from_matrix(const Eigen::MatrixXd& m);
  // rows x cols x pages.size(); every page must have the same size.
  static MatArray from_pages(const std::vector<Eigen::MatrixXd>& pages);
};

// Bounds of what one .mat file may hold. An uncompressed file within the input-file limit
// (common/input_file.hpp, 256 MB) holds at most 2^25 doubles; a compressed variable, or one
// stored in a narrower type (MATLAB saves integer-valued doubles as bytes), could claim far more
// memory than the file's size, so every file is held to that: at most kMaxMatEntries array
// entries and characters over all its variables, and at most kMaxMatInflatedBytes of data once
// its compressed variables are inflated.
inline constexpr std::size_t kMaxMatEntries = std::size_t{1} << 25;
inline constexpr std::size_t kMaxMatInflatedBytes = std::size_t{256} << 20;

// The variables of one .mat file: numeric arrays and string lists, by name, and the variables
// that were not read (name -> what they are: "a struct", "a logical array", ...).
struct MatContents {
  std::map<std::string, MatArray> arrays;
  std::map<std::string, std::vector<std::string>> strings;
  std::map<std::string, std::string> skipped;

  [[nodiscard]] bool has_array(const std::string& name) const { return arrays.count(name) > 0; }
  [[nodiscard]] bool has_strings(const std::string& name) const { return strings.count(name) > 0; }
  // The named array; an InputError naming `file` and the variable (and what it is, if it was
  // not read) if it is absent.
  [[nodiscard]] const MatArray& array(const std::string& name, const std::string& file) const;
};

// Reads every real numeric array of rank 2 or 3 as doubles (double, single and integer classes;
// an integer beyond 2^53 is an InputError) and every string list (cell array of char vectors, or
// a char matrix whose rows are the strings, trailing blanks removed). Variables of other classes
// (structs, logical, complex, sparse, cells of other things) are not read: they are listed in
// `skipped`, and a reader that needs one of them says what it found. The file goes through
// read_input_file first (a regular file within the input-file limit, recorded for resume
// fingerprints), and its structure is checked against its bytes before matio reads it: a truncated
// or corrupt file, a header whose dimensions do not match its data, a repeated variable name or
// more than kMaxMatEntries entries is an InputError naming the file and the variable, before
// anything is allocated for it.
MatContents read_mat_file(const std::string& path);

// Writes a MATLAB v5 file through a temporary file renamed into place.
void write_mat_file(const std::string& path, const MatContents& contents);

}  // namespace hale
