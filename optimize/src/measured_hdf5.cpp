// Plain HDF5 files through the HDF5 C library: a dataset per variable at the root, or the
// datasets of one group (a struct). Octave's `save -hdf5` layout (a group per variable holding
// the datasets "type" and "value") is unwrapped. Kinds and sizes are checked before reading.
#include <algorithm>
#include <cstring>
#include <utility>
#include <vector>

#include <hdf5.h>

#include "amcd/optimize/measured_data.hpp"
#include "measured_binary.hpp"

namespace amcd::optimize {
namespace {

// An HDF5 identifier closed on scope exit.
class Hid {
 public:
  Hid(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Hid(Hid&& o) noexcept : id_(std::exchange(o.id_, -1)), close_(o.close_) {}
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  Hid& operator=(Hid&& o) noexcept {
    std::swap(id_, o.id_);
    std::swap(close_, o.close_);
    return *this;
  }
  ~Hid() {
    if (id_ >= 0) close_(id_);
  }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

bool has_link(hid_t group, const char* name) { return H5Lexists(group, name, H5P_DEFAULT) > 0; }

// Octave's "type" dataset: a short fixed-length string ("matrix", "scalar", "scalar struct", ...).
std::string octave_type(hid_t group) {
  const Hid ds(H5Dopen2(group, "type", H5P_DEFAULT), H5Dclose);
  if (!ds.ok()) return "";
  const Hid file_type(H5Dget_type(ds.get()), H5Tclose);
  if (!file_type.ok() || H5Tget_class(file_type.get()) != H5T_STRING || H5Tis_variable_str(file_type.get()) > 0) return "";
  const std::size_t size = H5Tget_size(file_type.get());
  const Hid space(H5Dget_space(ds.get()), H5Sclose);
  if (size == 0 || size > 64 || !space.ok() || H5Sget_simple_extent_npoints(space.get()) != 1) return "";
  const Hid mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem.get(), size + 1);
  std::string text(size + 1, '\0');
  if (H5Dread(ds.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()) < 0) return "";
  return text.substr(0, std::strlen(text.c_str()));
}

// Octave types read: real matrices and scalars (double, single, integers) and scalar structs.
bool octave_numeric(const std::string& type) {
  static const std::vector<std::string> ok{"matrix", "scalar", "float matrix", "float scalar", "scalar struct"};
  if (std::find(ok.begin(), ok.end(), type) != ok.end()) return true;
  for (const char* i : {"int8 ", "int16 ", "int32 ", "int64 ", "uint8 ", "uint16 ", "uint32 ", "uint64 "})
    if (type == std::string(i) + "matrix" || type == std::string(i) + "scalar") return true;
  return false;
}

// The object `name` in `parent`, Octave's wrapper groups unwrapped: a dataset (a numeric
// vector) or a group (a struct).
Hid open_variable(hid_t parent, const std::string& name, const std::string& where) {
  Hid obj(H5Oopen(parent, name.c_str(), H5P_DEFAULT), H5Oclose);
  if (!obj.ok()) throw DataError(where + " cannot be opened (the file is truncated or damaged)");
  for (int depth = 0; depth < 4 && H5Iget_type(obj.get()) == H5I_GROUP && has_link(obj.get(), "type") &&
                      has_link(obj.get(), "value");
       ++depth) {
    const std::string type = octave_type(obj.get());
    if (type.find("range") != std::string::npos)
      throw DataError(where + " is an Octave range (a:b:c): save it as a matrix, e.g. x = x(:)");
    if (!octave_numeric(type))
      throw DataError(where + " is an Octave " + (type.empty() ? "value of unknown type" : "'" + type + "'") +
                      ", not a real numeric matrix, scalar or scalar struct");
    Hid value(H5Oopen(obj.get(), "value", H5P_DEFAULT), H5Oclose);
    if (!value.ok()) throw DataError(where + " cannot be opened (the file is truncated or damaged)");
    obj = std::move(value);
  }
  return obj;
}

// A numeric real vector dataset's values (`file_bytes`: the file's size, which contiguous data
// cannot pass); `total`: values read so far from the file.
std::vector<double> read_vector(hid_t obj, const std::string& where, std::size_t file_bytes, std::size_t& total) {
  if (H5Iget_type(obj) != H5I_DATASET) throw DataError(where + " is a group (a struct), not a numeric vector");
  const Hid type(H5Dget_type(obj), H5Tclose);
  switch (type.ok() ? H5Tget_class(type.get()) : H5T_NO_CLASS) {
    case H5T_INTEGER: case H5T_FLOAT: break;
    case H5T_STRING: throw DataError(where + " is text, not numbers");
    case H5T_COMPOUND: throw DataError(where + " is a compound (complex?) value, not real numbers");
    case H5T_ENUM: throw DataError(where + " is an enumeration (logical?), not numbers");
    default: throw DataError(where + " is not a numeric dataset");
  }
  const Hid space(H5Dget_space(obj), H5Sclose);
  const int rank = space.ok() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  if (rank < 0 || rank > 2) throw DataError(where + " has " + std::to_string(rank) + " dimensions, not a vector's 1 or 2");
  hsize_t dims[2] = {1, 1};
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  if (rank == 2 && dims[0] > 1 && dims[1] > 1)
    throw DataError(where + " is a " + std::to_string(dims[1]) + "x" + std::to_string(dims[0]) + " matrix, not a vector");
  const std::size_t n = rank == 0 ? 1 : static_cast<std::size_t>(rank == 1 ? dims[0] : dims[0] * dims[1]);
  if (n > kMaxBinaryValues - std::min(total, kMaxBinaryValues))
    throw DataError(where + " declares " + std::to_string(n) + " values, more than the limit of " +
                    std::to_string(kMaxBinaryValues) + " in all");
  const Hid plist(H5Dget_create_plist(obj), H5Pclose);
  const haddr_t offset = H5Dget_offset(obj);
  const std::size_t bytes = n * H5Tget_size(type.get());
  if (plist.ok() && H5Pget_layout(plist.get()) == H5D_CONTIGUOUS && n > 0 &&
      (offset == HADDR_UNDEF || offset > file_bytes || bytes > file_bytes - offset))
    throw DataError(where + " declares " + std::to_string(n) + " values (" + std::to_string(bytes) +
                    " bytes) beyond the file's " + std::to_string(file_bytes) + " bytes: the file is truncated or damaged");
  std::vector<double> v(n);
  if (n > 0 && H5Dread(obj, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw DataError(where + " cannot be read (the file is truncated or damaged)");
  total += n;
  return v;
}

herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* data) {
  auto* names = static_cast<std::vector<std::string>*>(data);
  names->push_back(name);
  return names->size() < 10000 ? 0 : 1;  // enough: stop
}

// The names in `group` (by name; at most 10000).
std::vector<std::string> link_names(hid_t group) {
  std::vector<std::string> names;
  H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_name, &names);
  return names;
}

// The wanted variables of `group` (`where`: the message's start, "FILE: variable " and the
// struct's "NAME." if any; `prefix`: that "NAME.").
std::vector<NamedVector> read_group(hid_t group, const std::string& where, const std::string& prefix,
                                    std::size_t file_bytes) {
  std::vector<NamedVector> out;
  std::size_t total = 0;
  for (const std::string& name : link_names(group)) {
    if (std::find(data_variable_names().begin(), data_variable_names().end(), name) == data_variable_names().end()) continue;
    const Hid v = open_variable(group, name, where + name);
    out.push_back({name, read_vector(v.get(), where + name, file_bytes, total), prefix + name});
  }
  return out;
}

}  // namespace

std::vector<NamedVector> read_hdf5_vectors(const std::string& path, std::size_t file_bytes) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // no error stacks on stderr: DataError says it
  const Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_file_locking(fapl.get(), false, true);
  const Hid file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose);
  if (!file.ok()) throw DataError(path + ": not a readable HDF5 file (truncated or damaged)");
  const Hid root(H5Gopen2(file.get(), "/", H5P_DEFAULT), H5Gclose);
  if (!root.ok()) throw DataError(path + ": not a readable HDF5 file (no root group)");
  if (has_link(root.get(), "TIME")) return read_group(root.get(), path + ": variable ", "", file_bytes);
  std::vector<std::string> holders;  // no TIME at the root: the one group (struct) holding one
  for (const std::string& name : link_names(root.get())) {
    H5O_info_t info;
    if (H5Oget_info_by_name2(root.get(), name.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0 || info.type != H5O_TYPE_GROUP)
      continue;
    const Hid g = open_variable(root.get(), name, path + ": variable " + name);
    if (H5Iget_type(g.get()) == H5I_GROUP && has_link(g.get(), "TIME")) holders.push_back(name);
  }
  if (holders.size() > 1)
    throw DataError(path + ": groups " + holders[0] + " and " + holders[1] + " both hold TIME: give one struct per file");
  if (holders.empty()) return {};  // run_of_vectors says: no TIME
  const Hid g = open_variable(root.get(), holders[0], path + ": variable " + holders[0]);
  return read_group(g.get(), path + ": variable " + holders[0] + ".", holders[0] + ".", file_bytes);
}

}  // namespace amcd::optimize
