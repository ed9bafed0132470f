#include "common/mat_io.hpp"

#include <matio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <type_traits>
#include <unistd.h>
#include <zlib.h>  // matio's own dependency (its pkg-config libraries include -lz)

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/input_file.hpp"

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
      if (d[i] > 127)
        throw InputError::in_variable(file, name, "non-ASCII character", "ASCII channel names");
      out.push_back(static_cast<char>(d[i]));
    }
  } else {
    throw InputError::in_variable(file, name, "char data of an unsupported encoding",
                                  "8- or 16-bit text");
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
      throw InputError::in_variable(file, key, "not a char array", "a cell array of strings");
    const auto rows = read_char_matrix(c, file, key);
    if (rows.size() > 1)
      throw InputError::in_variable(file, key, "a char matrix", "one string per cell");
    out.push_back(rows.empty() ? std::string() : rows.front());
  }
  return out;
}

// ---- Structure of a MATLAB v5 file ----------------------------------------------------------
// matio trusts the sizes written in a file: a variable that claims more data than the file holds
// is read short, a truncated last variable silently ends the list of variables, and the
// dimensions of a header are allocated as given (a flipped byte asked for 3 GB). So the structure
// of every variable is checked against the bytes before matio reads the file: the variables must
// tile the file exactly, every header's dimensions must agree with the data it holds, and all of
// them together stay within kMaxMatEntries and kMaxMatInflatedBytes.

// The bytes of a file, or of one element of it, read in the file's byte order.
class ByteView {
 public:
  ByteView(const unsigned char* data, std::size_t size, bool big_endian)
      : data_(data), size_(size), big_(big_endian) {}
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] const unsigned char* at(std::size_t i) const { return data_ + i; }
  // The caller checks that 4 bytes are there.
  [[nodiscard]] std::uint32_t u32(std::size_t i) const {
    const unsigned char* p = data_ + i;
    return big_ ? (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) |
                      (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]}
                : (std::uint32_t{p[3]} << 24) | (std::uint32_t{p[2]} << 16) |
                      (std::uint32_t{p[1]} << 8) | std::uint32_t{p[0]};
  }
  [[nodiscard]] ByteView sub(std::size_t i, std::size_t n) const { return {data_ + i, n, big_}; }
  [[nodiscard]] bool big_endian() const { return big_; }

 private:
  const unsigned char* data_;
  std::size_t size_;
  bool big_;
};

// One data element: its type, the size of its data, where the data starts and where the next
// element starts.
struct Element {
  std::uint32_t type = 0;
  std::size_t size = 0;
  std::size_t data = 0;
  std::size_t next = 0;
};

// The element at `i`: an 8-byte tag and its data padded to 8 bytes, or the small form (a 4-byte
// tag with the size in its upper half and up to 4 bytes of data). False if it does not fit.
bool element_at(const ByteView& b, std::size_t i, Element& e) {
  if (i > b.size() || b.size() - i < 8) return false;
  const std::uint32_t word = b.u32(i);
  if ((word >> 16) != 0) {
    e.type = word & 0xffffu;
    e.size = word >> 16;
    e.data = i + 4;
    e.next = i + 8;
    return e.size <= 4;
  }
  e.type = word;
  e.size = b.u32(i + 4);
  e.data = i + 8;
  if (e.size > b.size() - e.data) return false;
  // The padding of the last element of a variable may be missing.
  e.next = e.data + std::min<std::size_t>((e.size + 7) / 8 * 8, b.size() - e.data);
  return true;
}

// Bytes per entry of a numeric storage type (0: not numeric).
std::size_t numeric_width(std::uint32_t type) {
  switch (type) {
    case MAT_T_INT8:
    case MAT_T_UINT8:
      return 1;
    case MAT_T_INT16:
    case MAT_T_UINT16:
      return 2;
    case MAT_T_INT32:
    case MAT_T_UINT32:
    case MAT_T_SINGLE:
      return 4;
    case MAT_T_DOUBLE:
    case MAT_T_INT64:
    case MAT_T_UINT64:
      return 8;
    default:
      return 0;
  }
}

// Bytes per character of a char storage type (0: not text).
std::size_t char_width(std::uint32_t type) {
  switch (type) {
    case MAT_T_INT8:
    case MAT_T_UINT8:
    case MAT_T_UTF8:
      return 1;
    case MAT_T_INT16:
    case MAT_T_UINT16:
    case MAT_T_UTF16:
      return 2;
    default:
      return 0;
  }
}

std::string dims_text(const std::vector<std::size_t>& dims) {
  std::string s;
  for (std::size_t i = 0; i < dims.size(); ++i) s += (i ? "x" : "") + std::to_string(dims[i]);
  return s;
}

// One variable of a file: its name, where its element lies, and why it is not read (empty: read).
struct ScannedVariable {
  std::string name;
  std::string skipped;
  std::size_t offset = 0;  // of its tag in the file
  std::size_t bytes = 0;   // tag and data
};

// Real numeric arrays that are read, as doubles: double, single and integer classes (SciPy saves
// a Python integer as int64). Logical, complex and sparse arrays are not.
bool read_as_numbers(int cls, bool complex, bool logical) {
  if (complex || logical) return false;
  switch (cls) {
    case MAT_C_DOUBLE:
    case MAT_C_SINGLE:
    case MAT_C_INT8:
    case MAT_C_UINT8:
    case MAT_C_INT16:
    case MAT_C_UINT16:
    case MAT_C_INT32:
    case MAT_C_UINT32:
    case MAT_C_INT64:
    case MAT_C_UINT64:
      return true;
    default:
      return false;
  }
}

std::string class_text(int cls, bool complex, bool logical) {
  if (logical) return "a logical array";
  if (complex) return "a complex array";
  switch (cls) {
    case MAT_C_CELL:
      return "a cell array that holds more than text";
    case MAT_C_STRUCT:
      return "a struct";
    case MAT_C_OBJECT:
      return "an object";
    case MAT_C_SPARSE:
      return "a sparse array";
    case MAT_C_FUNCTION:
      return "a function handle";
    default:
      return "a variable of class " + std::to_string(cls);
  }
}

class MatScanner {
 public:
  MatScanner(const std::string& bytes, std::string path) : bytes_(bytes), path_(std::move(path)) {}

  // The variables in file order; an InputError for anything matio would misread.
  std::vector<ScannedVariable> scan() {
    const std::size_t size = bytes_.size();
    const auto* data = reinterpret_cast<const unsigned char*>(bytes_.data());
    if (size < 128)
      throw InputError::in_variable(
          path_, "", std::to_string(size) + " bytes",
          "a MATLAB v5 .mat file (a 128-byte header, then the variables)");
    const bool little = data[126] == 'I' && data[127] == 'M';
    const bool big = data[126] == 'M' && data[127] == 'I';
    if (!little && !big)
      throw InputError::in_variable(path_, "", "no MATLAB v5 header",
                                    "a MATLAB v5 .mat file (save -v7 or -v6, scipy.io.savemat)");
    const ByteView file(data, size, big);
    const unsigned version =
        big ? (unsigned{data[124]} << 8) | data[125] : (unsigned{data[125]} << 8) | data[124];
    if (version == 0x0200)
      throw InputError::in_variable(path_, "", "a MATLAB v7.3 (HDF5) file",
                                    "a MATLAB v5 file (save with -v7 or -v6, not -v7.3)");
    if (version != 0x0100)
      throw InputError::in_variable(path_, "", "header version " + std::to_string(version),
                                    "a MATLAB v5 .mat file (version 256)");
    std::vector<ScannedVariable> vars;
    std::set<std::string> seen;
    std::size_t pos = 128;
    while (pos < size) {
      const std::string label = "#" + std::to_string(vars.size() + 1);  // unnamed yet
      const std::size_t left = size - pos;
      if (left < 8)
        throw InputError::in_variable(path_, label,
                                      std::to_string(left) + " bytes after the last variable",
                                      "a complete variable (the file is truncated)");
      const std::uint32_t type = file.u32(pos);
      const std::size_t n = file.u32(pos + 4);
      if (n > left - 8)
        throw InputError::in_variable(path_, label,
                                      std::to_string(n) + " bytes declared, " +
                                          std::to_string(left - 8) + " left in the file",
                                      "a complete variable (the file is truncated)");
      std::string inflated;
      ByteView matrix = file.sub(pos + 8, n);
      if (type == MAT_T_COMPRESSED) {
        inflated = inflate_variable(data + pos + 8, n, label);
        const ByteView inner(reinterpret_cast<const unsigned char*>(inflated.data()),
                             inflated.size(), big);
        Element e;
        if (!compressed_matrix_at(inner, e))
          throw InputError::in_variable(path_, label, "compressed data that is not one array",
                                        "a well-formed MATLAB v5 variable (the file is corrupt)");
        matrix = inner.sub(e.data, e.size);
      } else if (type != MAT_T_MATRIX) {
        throw InputError::in_variable(
            path_, label, "an element of type " + std::to_string(type),
            "a MATLAB array (miMATRIX or miCOMPRESSED): the file is corrupt");
      }
      compressed_ = type == MAT_T_COMPRESSED;
      ScannedVariable v = scan_array(matrix, label, false);
      if (!seen.insert(v.name).second)
        throw InputError::in_variable(path_, v.name, "a second variable '" + v.name + "'",
                                      "each variable once");
      v.offset = pos;
      v.bytes = 8 + n;
      vars.push_back(std::move(v));
      pos += 8 + n;
    }
    return vars;
  }

 private:
  // The inflated bytes of one compressed variable, within what is left of kMaxMatInflatedBytes.
  std::string inflate_variable(const unsigned char* in, std::size_t n, const std::string& label) {
    z_stream z{};
    if (inflateInit(&z) != Z_OK) throw InputError(path_ + ": cannot initialise zlib");
    z.next_in = const_cast<unsigned char*>(in);  // zlib does not write its input
    z.avail_in = static_cast<uInt>(n);
    std::string out;
    std::vector<unsigned char> buffer(std::size_t{1} << 16);
    int rc = Z_OK;
    bool over = false;
    while (rc == Z_OK) {
      z.next_out = buffer.data();
      z.avail_out = static_cast<uInt>(buffer.size());
      rc = inflate(&z, Z_NO_FLUSH);
      if (rc != Z_OK && rc != Z_STREAM_END) break;
      const std::size_t got = buffer.size() - z.avail_out;
      if (got > kMaxMatInflatedBytes - inflated_bytes_ - out.size()) {
        over = true;
        break;
      }
      out.append(reinterpret_cast<const char*>(buffer.data()), got);
    }
    inflateEnd(&z);
    if (over)
      throw InputError::in_variable(
          path_, label,
          "more than " + std::to_string(kMaxMatInflatedBytes) + " bytes of data once inflated",
          "at most that much in a file (a compressed file is bounded like one "
          "that is not)");
    if (rc != Z_STREAM_END)
      throw InputError::in_variable(
          path_, label, "compressed data that does not inflate",
          "a complete compressed variable (the file is truncated or corrupt)");
    inflated_bytes_ += out.size();
    return out;
  }

  // Checks one array (the contents of a miMATRIX element): its name and whether it is read.
  ScannedVariable scan_array(const ByteView& m, const std::string& hint, bool in_cell) {
    Element flags, dims, name;
    auto corrupt = [&](const std::string& label, const std::string& what) {
      throw InputError::in_variable(path_, label, what,
                                    "a well-formed MATLAB v5 variable (the file is corrupt)");
    };
    if (!element_at(m, 0, flags) || (flags.type != MAT_T_UINT32 && flags.type != MAT_T_INT32) ||
        flags.size != 8)
      corrupt(hint, "unreadable array flags");
    const std::uint32_t f = m.u32(flags.data);
    const auto cls = static_cast<int>(f & 0xffu);
    const bool complex = (f & 0x0800u) != 0;
    const bool logical = (f & 0x0200u) != 0;
    if (!element_at(m, flags.next, dims) || dims.type != MAT_T_INT32 || dims.size % 4 != 0 ||
        dims.size < 8)
      corrupt(hint, "unreadable dimensions");
    if (!element_at(m, dims.next, name) || name.type != MAT_T_INT8)
      corrupt(hint, "unreadable name");
    std::string var_name(reinterpret_cast<const char*>(m.at(name.data)), name.size);
    var_name.resize(std::min(var_name.size(), var_name.find('\0')));  // as matio's C string
    const std::string label = var_name.empty() || in_cell ? hint : var_name;
    // The number of entries, exactly (the dimensions are 32-bit, so a product of up to 13 of
    // them can overflow 64 bits: that is a count no data can match either).
    std::vector<std::size_t> d;
    std::uint64_t entries = 1;
    bool overflow = false;
    for (std::size_t i = 0; i < dims.size / 4; ++i) {
      const auto di = static_cast<std::int32_t>(m.u32(dims.data + 4 * i));
      if (di < 0) corrupt(label, "a negative dimension");
      d.push_back(static_cast<std::size_t>(di));
      overflow =
          overflow || __builtin_mul_overflow(entries, static_cast<std::uint64_t>(di), &entries);
    }
    if (entries == 0) overflow = false;
    const std::string count = overflow ? std::string("too many") : std::to_string(entries);
    Element body;
    const bool has_body = element_at(m, name.next, body);
    // The data must be what the header says: a header that claims more (a flipped byte) would
    // have matio allocate it and read past the variable.
    auto check_body = [&](std::size_t width, bool at_least) {
      const std::uint64_t held = has_body ? body.size : 0;
      // entries <= held first: the product cannot overflow then.
      const bool matches =
          !overflow && entries <= held && (at_least ? true : held == entries * width);
      if (!matches)
        throw InputError::in_variable(path_, label,
                                      dims_text(d) + " (" + count + " entries) holding " +
                                          std::to_string(held) + " bytes of data",
                                      "data matching the dimensions (the file is corrupt)");
    };
    if (in_cell && cls != MAT_C_CHAR)
      throw InputError::in_variable(path_, hint, "not a char array", "a cell array of strings");
    ScannedVariable out{var_name, "", 0, 0};
    if (!in_cell && !read_as_numbers(cls, complex, logical) && cls != MAT_C_CHAR &&
        (cls != MAT_C_CELL || !cells_are_text(m, name.next, entries, overflow))) {
      // Not read, so not checked further: only its extent in the file (checked by scan()).
      out.skipped = class_text(cls, complex, logical);
      return out;
    }
    if (read_as_numbers(cls, complex, logical)) {
      const std::size_t width = has_body ? numeric_width(body.type) : 1;
      if (width == 0) corrupt(label, "numbers of storage type " + std::to_string(body.type));
      check_body(width, false);
    } else if (cls == MAT_C_CHAR) {
      const std::size_t width = has_body ? char_width(body.type) : 1;
      if (width == 0) corrupt(label, "text of storage type " + std::to_string(body.type));
      // UTF-8 takes at least one byte per character (the names must be ASCII: exactly one).
      check_body(width, has_body && body.type == MAT_T_UTF8);
    } else if (cls == MAT_C_CELL) {
      // Each cell is an element of its own: a count the data does not hold ends at the first
      // missing one, before matio allocates the cells.
      std::size_t at = name.next;
      for (std::uint64_t k = 0; !overflow && k < entries; ++k) {
        const std::string cell = label + "{" + std::to_string(k + 1) + "}";
        Element e;
        if (!cell_at(m, at, e)) corrupt(cell, "a missing or unreadable cell");
        scan_array(m.sub(e.data, e.size), cell, true);
        at = e.next;
      }
      if (overflow) corrupt(label, dims_text(d) + " cells");
    }
    // Consistent, and still more than any system file needs (integer-valued doubles stored as
    // bytes, or a compressed variable).
    if (entries > kMaxMatEntries - entries_)
      throw InputError::in_variable(
          path_, label, dims_text(d) + " (" + count + " entries)",
          "at most " + std::to_string(kMaxMatEntries) + " entries in all the variables of a file");
    entries_ += static_cast<std::size_t>(entries);
    return out;
  }

  // A cell array all of whose cells are char arrays (looked at, not checked: scan_array checks
  // them when the cell is read).
  bool cells_are_text(const ByteView& m, std::size_t at, std::uint64_t entries,
                      bool overflow) const {
    if (overflow) return true;  // refused as corrupt by the caller
    for (std::uint64_t k = 0; k < entries; ++k) {
      Element e, flags;
      if (!cell_at(m, at, e)) return true;  // corrupt: refused by the caller
      const ByteView cell = m.sub(e.data, e.size);
      if (!element_at(cell, 0, flags) || flags.size != 8) return true;
      if ((cell.u32(flags.data) & 0xffu) != MAT_C_CHAR) return false;
      at = e.next;
    }
    return true;
  }

  // The array inside a compressed variable. matio (1.5.23) declares each cell of a compressed
  // cell array 8 bytes longer than it writes (the padding of an empty name: 64 bytes declared,
  // 56 written for a short string), and the array so many bytes longer than the stream holds:
  // matio and SciPy read such files, so the array may declare more than the stream holds.
  static bool compressed_matrix_at(const ByteView& inner, Element& e) {
    if (element_at(inner, 0, e)) return e.type == MAT_T_MATRIX;
    if (inner.size() < 8 || (inner.u32(0) >> 16) != 0 || inner.u32(0) != MAT_T_MATRIX) return false;
    e.type = MAT_T_MATRIX;
    e.data = 8;
    e.size = inner.size() - 8;
    e.next = inner.size();
    return true;
  }

  // A cell at `at`: a miMATRIX element. Inside a compressed variable its extent is that of its
  // own parts (flags, dimensions, name, data), which may be less than it declares (above).
  bool cell_at(const ByteView& m, std::size_t at, Element& e) const {
    if (!compressed_) return element_at(m, at, e) && e.type == MAT_T_MATRIX;
    if (at > m.size() || m.size() - at < 8 || m.u32(at) != MAT_T_MATRIX) return false;
    const std::size_t declared = m.u32(at + 4);
    const ByteView body = m.sub(at + 8, std::min(declared, m.size() - at - 8));
    std::size_t end = 0;
    Element part;
    for (int k = 0; k < 4 && element_at(body, end, part); ++k) end = part.next;
    if (end == 0) return false;
    e.type = MAT_T_MATRIX;
    e.data = at + 8;
    e.size = end;
    e.next = e.data + end;
    return true;
  }

  const std::string& bytes_;
  std::string path_;
  bool compressed_ = false;  // the variable being scanned is compressed
  std::size_t entries_ = 0;
  std::size_t inflated_bytes_ = 0;
};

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
  if (it != arrays.end()) return it->second;
  const auto not_read = skipped.find(name);
  throw InputError::in_variable(file, name,
                                not_read == skipped.end() ? "<missing>" : not_read->second,
                                "a real numeric array");
}

namespace {

// The entries of a real numeric array of any class read_as_numbers accepts, as doubles; an integer
// beyond 2^53 would not be one exactly and is refused.
std::vector<double> numbers_of(const matvar_t* v, std::size_t n, const std::string& path,
                               const std::string& name) {
  std::vector<double> out(n);
  if (n == 0) return out;
  if (v->data == nullptr) throw InputError::in_variable(path, name, "unreadable data", "numbers");
  auto convert = [&](const auto* d) {
    using T = std::remove_cvref_t<decltype(d[0])>;
    for (std::size_t i = 0; i < n; ++i) {
      if constexpr (std::is_integral_v<T> && sizeof(T) == 8) {
        // Checked as integers: 2^53 + 1 would round to 2^53 as a double.
        constexpr std::uint64_t kExact = std::uint64_t{1} << 53;
        std::uint64_t magnitude = static_cast<std::uint64_t>(d[i]);
        if constexpr (std::is_signed_v<T>)
          if (d[i] < 0) magnitude = std::uint64_t{0} - magnitude;
        if (magnitude > kExact)
          throw InputError::in_variable(path, name, std::to_string(d[i]),
                                        "integers of magnitude at most 2^53 (exact as doubles)");
      }
      out[i] = static_cast<double>(d[i]);
    }
  };
  switch (v->class_type) {
    case MAT_C_DOUBLE:
      convert(static_cast<const double*>(v->data));
      break;
    case MAT_C_SINGLE:
      convert(static_cast<const float*>(v->data));
      break;
    case MAT_C_INT8:
      convert(static_cast<const std::int8_t*>(v->data));
      break;
    case MAT_C_UINT8:
      convert(static_cast<const std::uint8_t*>(v->data));
      break;
    case MAT_C_INT16:
      convert(static_cast<const std::int16_t*>(v->data));
      break;
    case MAT_C_UINT16:
      convert(static_cast<const std::uint16_t*>(v->data));
      break;
    case MAT_C_INT32:
      convert(static_cast<const std::int32_t*>(v->data));
      break;
    case MAT_C_UINT32:
      convert(static_cast<const std::uint32_t*>(v->data));
      break;
    case MAT_C_INT64:
      convert(static_cast<const std::int64_t*>(v->data));
      break;
    case MAT_C_UINT64:
      convert(static_cast<const std::uint64_t*>(v->data));
      break;
    default:
      throw InputError::in_variable(path, name, "unreadable data", "numbers");
  }
  return out;
}

// A copy of the file without the variables that are not read, for matio: it would parse them
// (a struct's fields, a sparse array's indices) although the scanner has not checked them.
class FilteredCopy {
 public:
  FilteredCopy(const std::string& bytes, const std::vector<ScannedVariable>& vars) {
    std::string kept = bytes.substr(0, 128);
    for (const ScannedVariable& v : vars)
      if (v.skipped.empty()) kept.append(bytes, v.offset, v.bytes);
    std::string pattern = (std::filesystem::temp_directory_path() / "hale-mat-XXXXXX").string();
    const int fd = mkstemp(pattern.data());
    if (fd < 0) throw InputError(pattern + ": cannot create a temporary file");
    path_ = pattern;
    const bool written = ::write(fd, kept.data(), kept.size()) == static_cast<ssize_t>(kept.size());
    ::close(fd);
    if (!written) throw InputError(path_ + ": cannot write a temporary file");
  }
  ~FilteredCopy() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  FilteredCopy(const FilteredCopy&) = delete;
  FilteredCopy& operator=(const FilteredCopy&) = delete;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace

MatContents read_mat_file(const std::string& path) {
  // Refuses a missing path, a folder or device and an oversized file, and records the read.
  const std::string bytes = read_input_file(path);
  const std::vector<ScannedVariable> vars = MatScanner(bytes, path).scan();
  MatContents out;
  std::vector<std::string> names;
  for (const ScannedVariable& v : vars) {
    if (v.skipped.empty()) {
      names.push_back(v.name);
    } else {
      out.skipped[v.name] = v.skipped;
    }
  }
  std::optional<FilteredCopy> copy;
  if (!out.skipped.empty()) copy.emplace(bytes, vars);
  MatHandle mat(Mat_Open(copy ? copy->path().c_str() : path.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw InputError(path + ": cannot open as a MATLAB .mat file");
  std::size_t count = 0;
  while (count < names.size()) {
    VarHandle v(Mat_VarReadNext(mat.get()));
    // matio ends the list at a variable it cannot read: that would drop it silently.
    const std::string name = v && v->name ? v->name : "";
    if (!v || name != names[count])
      throw InputError::in_variable(
          path, names[count], "a variable matio cannot read",
          "a readable MATLAB v5 variable (the file is corrupt or changed while read)");
    ++count;
    if (v->class_type == MAT_C_CHAR) {
      out.strings[name] = read_char_matrix(v.get(), path, name);
    } else if (v->class_type == MAT_C_CELL) {
      out.strings[name] = read_cell_strings(v.get(), path, name);
    } else {  // a real numeric array (the scanner let nothing else through)
      if (v->rank < 2 || v->rank > 3)
        throw InputError::in_variable(path, name, "an array of rank " + std::to_string(v->rank),
                                      "a 2-D or 3-D array");
      MatArray a;
      std::size_t n = 1;
      for (int i = 0; i < v->rank; ++i) {
        a.dims.push_back(v->dims[i]);
        n *= v->dims[i];
      }
      a.values = numbers_of(v.get(), n, path, name);
      out.arrays[name] = std::move(a);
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
