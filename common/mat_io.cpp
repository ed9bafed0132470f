#include "common/mat_io.hpp"

#include <matio.h>

#include <cstdio>
#include <memory>

#include "common/csv.hpp"
#include "common/error.hpp"

namespace hale {
namespace {

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatHandle = std::unique_ptr<mat_t, MatCloser>;
using VarHandle = std::unique_ptr<matvar_t, VarFreer>;

std::string char_data(const matvar_t* v, const std::string& file, const std::string& name) {
  // matio returns 8-bit data for ASCII/UTF-8 text and 16-bit data for MATLAB's UTF-16 chars.
  std::size_t n = 1;
  for (int i = 0; i < v->rank; ++i) n *= v->dims[i];
  std::string out;
  if (v->data == nullptr || n == 0) return out;
  if (v->data_type == MAT_T_UINT8 || v->data_type == MAT_T_INT8 || v->data_type == MAT_T_UTF8) {
    out.assign(static_cast<const char*>(v->data), n);
  } else if (v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_UTF16) {
    const auto* d = static_cast<const std::uint16_t*>(v->data);
    for (std::size_t i = 0; i < n; ++i) {
      if (d[i] > 127) throw InputError(file, name, "non-ASCII character", "ASCII channel names");
      out.push_back(static_cast<char>(d[i]));
    }
  } else {
    throw InputError(file, name, "char data of an unsupported encoding", "8- or 16-bit text");
  }
  return out;
}

std::string rstrip(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  return s;
}

std::vector<std::string> read_char_matrix(const matvar_t* v, const std::string& file,
                                          const std::string& name) {
  const std::string all = char_data(v, file, name);
  const std::size_t rows = v->dims[0];
  const std::size_t cols = v->rank > 1 ? v->dims[1] : 1;
  std::vector<std::string> out;
  if (rows == 0 || cols == 0) return out;
  // Column-major: character (r, c) is at r + c * rows.
  for (std::size_t r = 0; r < rows; ++r) {
    std::string s;
    for (std::size_t c = 0; c < cols; ++c) s.push_back(all[r + c * rows]);
    out.push_back(rstrip(s));
  }
  return out;
}

std::vector<std::string> read_cell_strings(matvar_t* v, const std::string& file,
                                           const std::string& name) {
  std::size_t n = 1;
  for (int i = 0; i < v->rank; ++i) n *= v->dims[i];
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n; ++i) {
    matvar_t* c = Mat_VarGetCell(v, static_cast<int>(i));
    const std::string key = name + "{" + std::to_string(i + 1) + "}";
    if (c == nullptr || c->class_type != MAT_C_CHAR)
      throw InputError(file, key, "not a char array", "a cell array of strings");
    const auto rows = read_char_matrix(c, file, key);
    if (rows.size() > 1) throw InputError(file, key, "a char matrix", "one string per cell");
    out.push_back(rows.empty() ? std::string() : rows.front());
  }
  return out;
}

void write_var(mat_t* mat, matvar_t* v, const std::string& path, const std::string& name) {
  if (v == nullptr) throw InputError(path + ": cannot create variable '" + name + "'");
  VarHandle hold(v);
  if (Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE) != 0)
    throw InputError(path + ": cannot write variable '" + name + "'");
}

}  // namespace

Eigen::MatrixXd MatArray::page(std::size_t k) const {
  HALE_DEMAND(k < pages(), "page index out of range");
  const std::size_t r = rows();
  const std::size_t c = cols();
  Eigen::MatrixXd m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
  std::copy_n(values.data() + k * r * c, r * c, m.data());
  return m;
}

Eigen::VectorXd MatArray::flat() const {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  std::copy(values.begin(), values.end(), v.data());
  return v;
}

MatArray MatArray::from_matrix(const Eigen::MatrixXd& m) {
  MatArray a;
  a.dims = {static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols())};
  a.values.assign(m.data(), m.data() + m.size());
  return a;
}

MatArray MatArray::from_pages(const std::vector<Eigen::MatrixXd>& pages_in) {
  HALE_DEMAND(!pages_in.empty(), "from_pages needs at least one page");
  MatArray a;
  const auto r = pages_in.front().rows();
  const auto c = pages_in.front().cols();
  a.dims = {static_cast<std::size_t>(r), static_cast<std::size_t>(c), pages_in.size()};
  a.values.reserve(static_cast<std::size_t>(r * c) * pages_in.size());
  for (const auto& p : pages_in) {
    HALE_DEMAND(p.rows() == r && p.cols() == c, "from_pages: pages of different sizes");
    a.values.insert(a.values.end(), p.data(), p.data() + p.size());
  }
  return a;
}

const MatArray& MatContents::array(const std::string& name, const std::string& file) const {
  const auto it = arrays.find(name);
  if (it == arrays.end()) throw InputError(file, name, "<missing>", "a double array");
  return it->second;
}

MatContents read_mat_file(const std::string& path) {
  MatHandle mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw InputError(path + ": cannot open as a MATLAB .mat file");
  MatContents out;
  while (true) {
    VarHandle v(Mat_VarReadNext(mat.get()));
    if (!v) break;
    const std::string name = v->name ? v->name : "";
    if (v->class_type == MAT_C_CHAR) {
      out.strings[name] = read_char_matrix(v.get(), path, name);
    } else if (v->class_type == MAT_C_CELL) {
      out.strings[name] = read_cell_strings(v.get(), path, name);
    } else if (v->class_type == MAT_C_DOUBLE && !v->isComplex && !v->isLogical) {
      if (v->rank < 2 || v->rank > 3)
        throw InputError(path, name, "an array of rank " + std::to_string(v->rank),
                         "a 2-D or 3-D double array");
      MatArray a;
      std::size_t n = 1;
      for (int i = 0; i < v->rank; ++i) {
        a.dims.push_back(v->dims[i]);
        n *= v->dims[i];
      }
      if (n > 0) {
        if (v->data == nullptr || v->data_type != MAT_T_DOUBLE)
          throw InputError(path, name, "unreadable data", "a double array");
        const auto* d = static_cast<const double*>(v->data);
        a.values.assign(d, d + n);
      }
      out.arrays[name] = std::move(a);
    } else {
      throw InputError(path, name, "a variable of another class (struct, integer, complex, ...)",
                       "a real double array or a list of strings");
    }
  }
  return out;
}

void write_mat_file(const std::string& path, const MatContents& contents) {
  TemporaryOutput out(path);  // removes the temporary file if anything below throws
  const std::string& tmp = out.tmp();
  {
    MatHandle mat(Mat_CreateVer(tmp.c_str(), nullptr, MAT_FT_MAT5));
    if (!mat) throw InputError(path + ": cannot create file");
    for (const auto& [name, a] : contents.arrays) {
      HALE_DEMAND(a.dims.size() >= 2 && a.dims.size() <= 3, "mat arrays have rank 2 or 3");
      std::vector<std::size_t> dims = a.dims;
      // matio does not modify the data it writes; the cast only satisfies its C signature.
      auto* data = const_cast<double*>(a.values.data());
      write_var(
          mat.get(),
          Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, static_cast<int>(dims.size()),
                        dims.data(), data, MAT_F_DONT_COPY_DATA),
          path, name);
    }
    for (const auto& [name, list] : contents.strings) {
      std::size_t cell_dims[2] = {1, list.size()};
      matvar_t* cell =
          Mat_VarCreate(name.c_str(), MAT_C_CELL, MAT_T_CELL, 2, cell_dims, nullptr, 0);
      if (cell == nullptr) throw InputError(path + ": cannot create variable '" + name + "'");
      for (std::size_t i = 0; i < list.size(); ++i) {
        std::size_t dims[2] = {1, list[i].size()};
        // The cell takes ownership of the element and copies the characters.
        matvar_t* s = Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, dims,
                                    const_cast<char*>(list[i].data()), 0);
        Mat_VarSetCell(cell, static_cast<int>(i), s);
      }
      write_var(mat.get(), cell, path, name);
    }
  }
  out.commit();
}

}  // namespace hale
