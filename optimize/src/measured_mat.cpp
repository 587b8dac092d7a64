// MAT-files through matio: v5 and v7 (zlib) and v7.3 (HDF5). Every variable's kind and size is
// checked from its header before its data is read; a v5 file's top-level tags are walked first,
// so a truncated file is refused as such, not read up to the cut.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>

#include <matio.h>

#include "amcd/optimize/measured_data.hpp"
#include "measured_binary.hpp"

namespace amcd::optimize {
namespace {

thread_local std::string matio_message;  // matio's last error, for the DataError

void quiet_log(int level, char* message) {
  if (level & (MATIO_LOG_LEVEL_ERROR | MATIO_LOG_LEVEL_CRITICAL)) matio_message = message ? message : "";
}

std::string matio_said() { return matio_message.empty() ? "" : " (matio: " + matio_message + ")"; }

struct MatClose {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFree {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using VarPtr = std::unique_ptr<matvar_t, VarFree>;

std::uint32_t word(const std::string& c, std::size_t at, bool swap) {
  std::uint32_t w = 0;
  std::memcpy(&w, c.data() + at, 4);
  return swap ? __builtin_bswap32(w) : w;
}

// A v5 file: 128-byte header, then tags (type, bytes) whose payloads must end inside the file.
void check_v5_layout(const std::string& path, const std::string& c) {
  if (c.size() < 128) throw DataError(path + ": the MAT-file is truncated inside its 128-byte header");
  const bool swap = c.compare(126, 2, "MI") == 0;
  if (!swap && c.compare(126, 2, "IM") != 0) throw DataError(path + ": the MAT-file header has no endian mark (IM/MI)");
  for (std::size_t at = 128; at < c.size();) {
    if (c.size() - at < 8) throw DataError(path + ": the MAT-file is truncated (a partial tag at byte " + std::to_string(at) + ")");
    const std::uint32_t type = word(c, at, swap), bytes = word(c, at + 4, swap);
    const std::size_t end = at + 8 + bytes + (type == 15 ? 0 : (8 - bytes % 8) % 8);  // 15: miCOMPRESSED, unpadded
    if (end > c.size() + (type == 15 ? 0 : 7))
      throw DataError(path + ": the MAT-file is truncated: the variable at byte " + std::to_string(at) + " declares " +
                      std::to_string(bytes) + " bytes, the file ends at " + std::to_string(c.size()));
    at = end;
  }
}

bool is_wanted(const char* name) {
  if (!name) return false;
  for (const std::string& n : data_variable_names())
    if (n == name) return true;
  return false;
}

// A numeric real vector of at most kMaxBinaryValues values (`v5_raw`: its data is stored
// uncompressed in a file of `file_bytes`). Returns its length.
std::size_t check_vector(const matvar_t& v, const std::string& where, bool v5_raw, std::size_t file_bytes) {
  switch (v.class_type) {
    case MAT_C_CHAR: throw DataError(where + " is text (a char array), not numbers");
    case MAT_C_CELL: throw DataError(where + " is a cell array, not a numeric vector");
    case MAT_C_STRUCT: throw DataError(where + " is a struct, not a numeric vector");
    case MAT_C_SPARSE: throw DataError(where + " is sparse: save it full (full(x))");
    case MAT_C_DOUBLE: case MAT_C_SINGLE: case MAT_C_INT8: case MAT_C_UINT8: case MAT_C_INT16: case MAT_C_UINT16:
    case MAT_C_INT32: case MAT_C_UINT32: case MAT_C_INT64: case MAT_C_UINT64: break;
    default: throw DataError(where + " is not a numeric array (MAT class " + std::to_string(v.class_type) + ")");
  }
  if (v.isComplex) throw DataError(where + " is complex, not real");
  if (v.isLogical) throw DataError(where + " is logical, not numbers");
  if (v.rank != 2 || !v.dims) throw DataError(where + " has " + std::to_string(v.rank) + " dimensions, not a vector's 2");
  const std::size_t rows = v.dims[0], cols = v.dims[1];
  if (rows > 1 && cols > 1)
    throw DataError(where + " is a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix, not a vector");
  const std::size_t n = rows * cols;  // one of them is 0 or 1: no overflow
  if (n > kMaxBinaryValues)
    throw DataError(where + " declares " + std::to_string(n) + " values, more than the limit of " + std::to_string(kMaxBinaryValues));
  const std::size_t bytes = n * std::max<std::size_t>(Mat_SizeOf(v.data_type), 1);
  if (v5_raw && bytes > file_bytes)
    throw DataError(where + " declares " + std::to_string(n) + " values (" + std::to_string(bytes) + " bytes) in a file of " +
                    std::to_string(file_bytes) + " bytes: the file is truncated or damaged");
  return n;
}

template <class T>
void append(const void* data, std::size_t n, std::vector<double>& out) {
  const T* p = static_cast<const T*>(data);
  for (std::size_t i = 0; i < n; ++i) out.push_back(static_cast<double>(p[i]));
}

// The values of a read variable (any numeric class), as doubles.
std::vector<double> values_of(const matvar_t& v, std::size_t n, const std::string& where) {
  std::vector<double> out;
  if (n == 0) return out;
  if (!v.data) throw DataError(where + ": its data cannot be read (the file is truncated or damaged)" + matio_said());
  out.reserve(n);
  switch (v.class_type) {
    case MAT_C_DOUBLE: append<double>(v.data, n, out); break;
    case MAT_C_SINGLE: append<float>(v.data, n, out); break;
    case MAT_C_INT8: append<std::int8_t>(v.data, n, out); break;
    case MAT_C_UINT8: append<std::uint8_t>(v.data, n, out); break;
    case MAT_C_INT16: append<std::int16_t>(v.data, n, out); break;
    case MAT_C_UINT16: append<std::uint16_t>(v.data, n, out); break;
    case MAT_C_INT32: append<std::int32_t>(v.data, n, out); break;
    case MAT_C_UINT32: append<std::uint32_t>(v.data, n, out); break;
    case MAT_C_INT64: append<std::int64_t>(v.data, n, out); break;
    default: append<std::uint64_t>(v.data, n, out); break;
  }
  return out;
}

// A struct's fields (of its first element), none if its field table is missing or short (a
// damaged file: matio's own lookup would read past it).
std::vector<matvar_t*> fields(const matvar_t& s) {
  const unsigned n = Mat_VarGetNumberOfFields(const_cast<matvar_t*>(&s));
  if (!s.data || n == 0 || s.nbytes < n * sizeof(matvar_t*)) return {};
  matvar_t* const* f = static_cast<matvar_t* const*>(s.data);
  return std::vector<matvar_t*>(f, f + n);
}

// The field `name` of the struct `s`, or null.
matvar_t* field(const matvar_t& s, const std::string& name) {
  for (matvar_t* f : fields(s))
    if (f && f->name && name == f->name) return f;
  return nullptr;
}

// A struct's header as matio read it: 2-D, at most kMaxBinaryValues elements, its field table
// there if it has fields.
bool struct_readable(const matvar_t& s) {
  if (s.rank != 2 || !s.dims || s.dims[0] > kMaxBinaryValues || s.dims[1] > kMaxBinaryValues ||
      s.dims[0] * s.dims[1] > kMaxBinaryValues)
    return false;
  return Mat_VarGetNumberOfFields(const_cast<matvar_t*>(&s)) == 0 || s.dims[0] * s.dims[1] == 0 || !fields(s).empty();
}

// What the header pass found: the wanted top-level variables and the structs with a TIME field.
struct MatIndex {
  std::vector<std::string> top;      // wanted names at the top level, in file order
  std::vector<std::string> structs;  // structs holding TIME
};

// The header pass: every variable's info, checked (top-level wanted ones, and a TIME-holding
// struct's fields, all of which are read with it).
MatIndex index_mat(mat_t* mat, const std::string& path, bool v5, std::size_t file_bytes) {
  MatIndex x;
  std::size_t total = 0;
  for (VarPtr v(Mat_VarReadNextInfo(mat)); v; v.reset(Mat_VarReadNextInfo(mat))) {
    const std::string name = v->name ? v->name : "";
    const bool raw = v5 && v->compression == MAT_COMPRESSION_NONE;
    if (is_wanted(v->name)) {
      total += check_vector(*v, path + ": variable " + name, raw, file_bytes);
      if (std::find(x.top.begin(), x.top.end(), name) == x.top.end()) x.top.push_back(name);
    } else if (v->class_type == MAT_C_STRUCT && !struct_readable(*v)) {
      throw DataError(path + ": variable " + name + " is a struct whose size or fields cannot be read (the file is "
                      "truncated or damaged, or it declares more than " + std::to_string(kMaxBinaryValues) + " elements)");
    } else if (v->class_type == MAT_C_STRUCT && field(*v, "TIME")) {
      if (v->rank != 2 || !v->dims || v->dims[0] * v->dims[1] != 1)
        throw DataError(path + ": variable " + name + " is a struct array: give one struct (1x1)");
      for (matvar_t* f : fields(*v)) {
        if (f && is_wanted(f->name)) total += check_vector(*f, path + ": variable " + name + "." + f->name, raw, file_bytes);
        else if (f && f->dims && f->rank == 2)  // read with the struct: counted, saturating
          total += f->dims[0] > kMaxBinaryValues || f->dims[1] > kMaxBinaryValues ? kMaxBinaryValues + 1 : f->dims[0] * f->dims[1];
      }
      x.structs.push_back(name);
    }
    if (total > kMaxBinaryValues)
      throw DataError(path + ": variable " + name + ": the file's vectors declare more than " + std::to_string(kMaxBinaryValues) +
                      " values in all");
  }
  return x;
}

}  // namespace

std::vector<NamedVector> read_mat_vectors(const std::string& path, const std::string& content) {
  static std::once_flag quiet;
  std::call_once(quiet, [] { Mat_LogInitFunc("amcd", quiet_log); });
  matio_message.clear();
  const bool v5 = content.compare(0, 19, "MATLAB 5.0 MAT-file") == 0;
  if (v5) check_v5_layout(path, content);
  std::unique_ptr<mat_t, MatClose> mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw DataError(path + ": not a readable MAT-file (truncated or damaged)" + matio_said());
  const MatIndex x = index_mat(mat.get(), path, v5, content.size());
  std::vector<NamedVector> out;
  if (x.top.empty() && x.structs.size() > 1)
    throw DataError(path + ": variables " + x.structs[0] + " and " + x.structs[1] + " are both structs with a TIME field: give one");
  const bool in_struct = x.top.empty() && x.structs.size() == 1;
  if (!in_struct) {
    for (const std::string& name : x.top) {  // file order (run_of_vectors sorts them)
      const VarPtr v(Mat_VarRead(mat.get(), name.c_str()));
      const std::string where = path + ": variable " + name;
      if (!v) throw DataError(where + ": cannot be read (the file is truncated or damaged)" + matio_said());
      out.push_back({name, values_of(*v, check_vector(*v, where, false, 0), where), name});
    }
    return out;
  }
  const VarPtr s(Mat_VarRead(mat.get(), x.structs[0].c_str()));
  if (!s) throw DataError(path + ": variable " + x.structs[0] + ": cannot be read (the file is truncated or damaged)" + matio_said());
  for (matvar_t* f : fields(*s)) {  // the struct's field order
    if (!f || !is_wanted(f->name) || field(*s, f->name) != f) continue;  // a repeated name: its first field
    const std::string name = f->name, where = path + ": variable " + x.structs[0] + "." + name;
    out.push_back({name, values_of(*f, check_vector(*f, where, false, 0), where), x.structs[0] + "." + name});
  }
  return out;
}

}  // namespace amcd::optimize
