#include "flexrom/core/hdf5_io.h"

#include <hdf5.h>

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "flexrom/core/errors.h"

namespace flexrom::core {

namespace {
void check(herr_t rc, const std::string& what) {
  if (rc < 0) throw std::runtime_error("HDF5: " + what + " failed");
}
}  // namespace

H5Writer::H5Writer(const std::string& path) : path_(path), tmp_(path + ".tmp") {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  file_ = H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) throw InputError(path + ": cannot create HDF5 file");
}

H5Writer::~H5Writer() {
  if (file_ >= 0) H5Fclose(file_);
  if (!committed_) std::remove(tmp_.c_str());
}

void H5Writer::group(const std::string& name) {
  hid_t g = H5Gcreate2(file_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  check(g, "create group " + name);
  H5Gclose(g);
}

void H5Writer::write(const std::string& name, const Eigen::VectorXd& v) {
  hsize_t dims[1] = {static_cast<hsize_t>(v.size())};
  hid_t sp = H5Screate_simple(1, dims, nullptr);
  hid_t ds = H5Dcreate2(file_, name.c_str(), H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  check(ds, "create " + name);
  check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "write " + name);
  H5Dclose(ds);
  H5Sclose(sp);
}

void H5Writer::write(const std::string& name, const Eigen::MatrixXd& m) {
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> r = m;
  hsize_t dims[2] = {static_cast<hsize_t>(m.rows()), static_cast<hsize_t>(m.cols())};
  hid_t sp = H5Screate_simple(2, dims, nullptr);
  hid_t ds = H5Dcreate2(file_, name.c_str(), H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  check(ds, "create " + name);
  check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, r.data()), "write " + name);
  H5Dclose(ds);
  H5Sclose(sp);
}

void H5Writer::write(const std::string& name, const std::vector<long>& v) {
  hsize_t dims[1] = {static_cast<hsize_t>(v.size())};
  hid_t sp = H5Screate_simple(1, dims, nullptr);
  hid_t ds = H5Dcreate2(file_, name.c_str(), H5T_STD_I64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  check(ds, "create " + name);
  check(H5Dwrite(ds, H5T_NATIVE_LONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "write " + name);
  H5Dclose(ds);
  H5Sclose(sp);
}

void H5Writer::attribute(const std::string& object, const std::string& name, const std::string& value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t at = H5Acreate_by_name(file_, object.c_str(), name.c_str(), type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  check(at, "attribute " + name);
  check(H5Awrite(at, type, value.c_str()), "write attribute " + name);
  H5Aclose(at);
  H5Sclose(sp);
  H5Tclose(type);
}

void H5Writer::attribute(const std::string& object, const std::string& name, double value) {
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t at = H5Acreate_by_name(file_, object.c_str(), name.c_str(), H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT,
                               H5P_DEFAULT);
  check(at, "attribute " + name);
  check(H5Awrite(at, H5T_NATIVE_DOUBLE, &value), "write attribute " + name);
  H5Aclose(at);
  H5Sclose(sp);
}

void H5Writer::attribute(const std::string& object, const std::string& name, long value) {
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t at = H5Acreate_by_name(file_, object.c_str(), name.c_str(), H5T_STD_I64LE, sp, H5P_DEFAULT, H5P_DEFAULT,
                               H5P_DEFAULT);
  check(at, "attribute " + name);
  check(H5Awrite(at, H5T_NATIVE_LONG, &value), "write attribute " + name);
  H5Aclose(at);
  H5Sclose(sp);
}

void H5Writer::create_chunked(const std::string& name, const std::vector<long>& dims, long chunk_first) {
  if (dims.empty() || dims.size() > 3) throw std::invalid_argument("H5Writer::create_chunked: rank 1 to 3");
  int rank = int(dims.size());
  hsize_t d[3] = {0, 0, 0}, c[3] = {1, 1, 1};
  for (int i = 0; i < rank; ++i) {
    d[i] = hsize_t(dims[size_t(i)]);
    c[i] = std::max<hsize_t>(1, d[i]);
  }
  c[0] = hsize_t(std::clamp<long>(chunk_first, 1, std::max<long>(1, dims[0])));
  hid_t sp = H5Screate_simple(rank, d, nullptr);
  hid_t pl = H5Pcreate(H5P_DATASET_CREATE);
  check(H5Pset_chunk(pl, rank, c), "chunk " + name);
  hid_t ds = H5Dcreate2(file_, name.c_str(), H5T_IEEE_F64LE, sp, H5P_DEFAULT, pl, H5P_DEFAULT);
  H5Pclose(pl);
  H5Sclose(sp);
  check(ds, "create " + name);
  H5Dclose(ds);
}

void H5Writer::write_block(const std::string& name, long first, long count, const double* data) {
  hid_t ds = H5Dopen2(file_, name.c_str(), H5P_DEFAULT);
  check(ds, "open " + name);
  hid_t fs = H5Dget_space(ds);
  int rank = H5Sget_simple_extent_ndims(fs);
  hsize_t d[3] = {1, 1, 1};
  H5Sget_simple_extent_dims(fs, d, nullptr);
  if (first < 0 || count < 0 || hsize_t(first + count) > d[0]) {
    H5Sclose(fs);
    H5Dclose(ds);
    throw std::out_of_range("H5Writer::write_block: rows outside " + name);
  }
  hsize_t start[3] = {hsize_t(first), 0, 0}, n[3] = {hsize_t(count), d[1], d[2]};
  check(H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, n, nullptr), "select " + name);
  hid_t ms = H5Screate_simple(rank, n, nullptr);
  herr_t rc = count > 0 ? H5Dwrite(ds, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, data) : 0;
  H5Sclose(ms);
  H5Sclose(fs);
  H5Dclose(ds);
  check(rc, "write " + name);
}

void H5Writer::commit() {
  check(H5Fclose(file_), "close");
  file_ = -1;
  std::filesystem::rename(tmp_, path_);
  committed_ = true;
}

H5Reader::H5Reader(const std::string& path) : path_(path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": cannot open: no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": cannot open: not a regular file");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path + ": not an HDF5 file");
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) throw InputError(path + ": cannot open HDF5 file (damaged or truncated?)");
}

H5Reader::~H5Reader() {
  if (file_ >= 0) H5Fclose(file_);
}

namespace {
// An HDF5 identifier closed when it goes out of scope (so that a throw leaks nothing).
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~Handle() {
    if (id >= 0) close(id);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
};

// Largest dataset read whole: a file may declare any extent (unwritten chunks read as the fill
// value), so the values a dataset declares are bounded by what it stores (1024x for compression)
// or 64 MiB, whichever is larger, before memory is allocated for them.
void check_extent(hid_t ds, hsize_t values, const std::string& path, const std::string& name) {
  const double bytes = 8.0 * double(values);
  const double stored = double(H5Dget_storage_size(ds));
  // values declared but none stored (an unwritten dataset: libhdf5 would hand back its fill value,
  // up to the 64 MiB below, after a memset per read: a fuzz timeout), or far more than the
  // stored bytes could hold even compressed
  if (values > 0 && (stored == 0 || bytes > std::max(64.0 * (1 << 20), 1024.0 * stored)))
    throw InputError(fmt::format("{}: dataset {} declares {} values but stores {} bytes (damaged file?)", path, name,
                                 values, stored));
}
}  // namespace

// Opens a numeric dataset of rank <= max_rank: its extent in `dims` (padded with 1).
static hid_t open_numeric(hid_t file, const std::string& path, const std::string& name, int max_rank,
                          std::vector<hsize_t>& dims) {
  if (name.empty() || name[0] != '/' || H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0)
    throw InputError(path + ": dataset " + name + " not found");
  hid_t ds = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (ds < 0) throw InputError(path + ": " + name + " is not a dataset");
  Handle type(H5Dget_type(ds), H5Tclose);
  H5T_class_t cls = type.id >= 0 ? H5Tget_class(type.id) : H5T_NO_CLASS;
  Handle space(H5Dget_space(ds), H5Sclose);
  int rank = space.id >= 0 ? H5Sget_simple_extent_ndims(space.id) : -1;
  if ((cls != H5T_INTEGER && cls != H5T_FLOAT) || rank < 0 || rank > max_rank) {
    H5Dclose(ds);
    if (cls != H5T_INTEGER && cls != H5T_FLOAT) throw InputError(path + ": dataset " + name + " does not hold numbers");
    throw InputError(fmt::format("{}: dataset {} has {} dimensions, at most {} expected", path, name, rank, max_rank));
  }
  dims.assign(size_t(std::max(rank, 1)), 1);
  if (rank > 0) H5Sget_simple_extent_dims(space.id, dims.data(), nullptr);
  hsize_t n = 1;
  for (hsize_t d : dims) n = d != 0 && n > std::numeric_limits<hsize_t>::max() / d ? std::numeric_limits<hsize_t>::max() : n * d;
  try {
    check_extent(ds, n, path, name);
  } catch (...) {
    H5Dclose(ds);
    throw;
  }
  return ds;
}

bool H5Reader::exists(const std::string& name) const {
  // H5Lexists checks only the last link: every group on the way must exist first
  if (name.empty() || name[0] != '/') return false;
  for (size_t p = name.find('/', 1); p != std::string::npos; p = name.find('/', p + 1))
    if (H5Lexists(file_, name.substr(0, p).c_str(), H5P_DEFAULT) <= 0) return false;
  return name == "/" || H5Lexists(file_, name.c_str(), H5P_DEFAULT) > 0;
}

Eigen::MatrixXd H5Reader::matrix(const std::string& name) const {
  if (!exists(name)) throw InputError(path_ + ": dataset " + name + " not found");
  std::vector<hsize_t> dims;
  Handle ds(open_numeric(file_, path_, name, 2, dims), H5Dclose);
  long rows = long(dims[0]), cols = dims.size() == 2 ? long(dims[1]) : 1;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> r(rows, cols);
  if (rows * cols > 0 && H5Dread(ds.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, r.data()) < 0)
    throw InputError(path_ + ": cannot read " + name + " as numbers (damaged file?)");
  return r;
}

std::vector<long> H5Reader::integers(const std::string& name) const {
  if (!exists(name)) throw InputError(path_ + ": dataset " + name + " not found");
  std::vector<hsize_t> dims;
  Handle ds(open_numeric(file_, path_, name, 1, dims), H5Dclose);
  Handle type(H5Dget_type(ds.id), H5Tclose);
  if (H5Tget_class(type.id) != H5T_INTEGER) throw InputError(path_ + ": dataset " + name + " must hold integers");
  std::vector<long> v(static_cast<size_t>(dims[0]));
  if (!v.empty() && H5Dread(ds.id, H5T_NATIVE_LONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw InputError(path_ + ": cannot read " + name + " as integers (damaged file?)");
  return v;
}

std::string H5Reader::string_attribute(const std::string& object, const std::string& name) const {
  if (!has_attribute(object, name)) throw InputError(path_ + ": attribute " + object + "/" + name + " not found");
  Handle at(H5Aopen_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (at.id < 0) throw InputError(path_ + ": attribute " + object + "/" + name + " cannot be opened");
  Handle type(H5Aget_type(at.id), H5Tclose);
  Handle space(H5Aget_space(at.id), H5Sclose);
  const std::string what = path_ + ": attribute " + object + (object == "/" ? "" : "/") + name;
  if (H5Tget_class(type.id) != H5T_STRING) throw InputError(what + " is not a string");
  if (H5Sget_simple_extent_npoints(space.id) != 1) throw InputError(what + " is not a single string");
  std::string s;
  if (H5Tis_variable_str(type.id) > 0) {
    char* p = nullptr;
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.id, H5T_VARIABLE);
    H5Tset_cset(mem.id, H5Tget_cset(type.id));  // h5py writes UTF-8: no conversion to ASCII
    if (H5Aread(at.id, mem.id, &p) < 0) throw InputError(what + " cannot be read");
    if (p) s = p;
    H5free_memory(p);
  } else {
    size_t n = H5Tget_size(type.id);
    if (n == 0 || n > (1u << 20)) throw InputError(what + " has an implausible length");
    s.assign(n, '\0');
    if (H5Aread(at.id, type.id, s.data()) < 0) throw InputError(what + " cannot be read");
  }
  while (!s.empty() && s.back() == '\0') s.pop_back();
  if (auto z = s.find('\0'); z != std::string::npos) s.resize(z);
  return s;
}

double H5Reader::double_attribute(const std::string& object, const std::string& name) const {
  if (!has_attribute(object, name)) throw InputError(path_ + ": attribute " + object + "/" + name + " not found");
  Handle at(H5Aopen_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  Handle type(at.id >= 0 ? H5Aget_type(at.id) : -1, H5Tclose);
  Handle space(at.id >= 0 ? H5Aget_space(at.id) : -1, H5Sclose);
  H5T_class_t cls = type.id >= 0 ? H5Tget_class(type.id) : H5T_NO_CLASS;
  double v = 0;
  if ((cls != H5T_INTEGER && cls != H5T_FLOAT) || H5Sget_simple_extent_npoints(space.id) != 1 ||
      H5Aread(at.id, H5T_NATIVE_DOUBLE, &v) < 0)
    throw InputError(path_ + ": attribute " + object + "/" + name + " is not a number");
  return v;
}

bool H5Reader::has_attribute(const std::string& object, const std::string& name) const {
  if (object != "/" && !exists(object)) return false;
  return H5Aexists_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

std::vector<long> H5Reader::dims(const std::string& name) const {
  if (!exists(name)) throw InputError(path_ + ": dataset " + name + " not found");
  Handle ds(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (ds.id < 0) throw InputError(path_ + ": " + name + " is not a dataset");
  Handle sp(H5Dget_space(ds.id), H5Sclose);
  int rank = H5Sget_simple_extent_ndims(sp.id);
  if (rank > 32) throw InputError(path_ + ": dataset " + name + " has an implausible rank");
  std::vector<hsize_t> d(size_t(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(sp.id, d.data(), nullptr);
  for (hsize_t x : d)
    if (x > hsize_t(std::numeric_limits<long>::max() / 16))
      throw InputError(path_ + ": dataset " + name + " has an implausible extent");
  return std::vector<long>(d.begin(), d.end());
}

std::vector<std::string> H5Reader::children(const std::string& group) const {
  // Everything read here comes from the file and is checked before use: a damaged group (its
  // info or a member's name unreadable, a link count no surface file has) is an InputError
  // naming the file and group, never a bare HDF5 failure or a skipped member (fuzz finding,
  // tests/fuzz/surface_hdf5/).
  constexpr hsize_t max_members = hsize_t(1) << 24;  // far above any step count; a garbage count is larger
  std::vector<std::string> names;
  Handle g(H5Gopen2(file_, group.c_str(), H5P_DEFAULT), H5Gclose);
  if (g.id < 0) throw InputError(path_ + ": group " + group + " not found");
  H5G_info_t info;
  if (H5Gget_info(g.id, &info) < 0) throw InputError(path_ + ": group " + group + " cannot be read (damaged file?)");
  if (info.nlinks > max_members)
    throw InputError(fmt::format("{}: group {} claims {} members (damaged file?)", path_, group, info.nlinks));
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    ssize_t n = H5Lget_name_by_idx(g.id, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    std::string s(n > 0 ? size_t(n) + 1 : 1, '\0');
    if (n <= 0 || H5Lget_name_by_idx(g.id, ".", H5_INDEX_NAME, H5_ITER_INC, i, s.data(), size_t(n) + 1, H5P_DEFAULT) != n)
      throw InputError(fmt::format("{}: group {}: the name of member {} cannot be read (damaged file?)", path_, group, i));
    s.resize(size_t(n));
    names.push_back(s);
  }
  return names;
}

void H5Reader::read_block(const std::string& name, long first, long count, double* data) const {
  if (!exists(name)) throw InputError(path_ + ": dataset " + name + " not found");
  std::vector<hsize_t> d;
  Handle ds(open_numeric(file_, path_, name, 3, d), H5Dclose);
  const int rank = int(d.size());
  d.resize(3, 1);
  if (first < 0 || count < 0 || hsize_t(first + count) > d[0])
    throw InputError(path_ + ": dataset " + name + ": rows " + std::to_string(first) + ".." +
                     std::to_string(first + count) + " outside its " + std::to_string(d[0]) + " rows");
  if (count == 0 || d[1] * d[2] == 0) return;
  Handle fs(H5Dget_space(ds.id), H5Sclose);
  hsize_t start[3] = {hsize_t(first), 0, 0}, n[3] = {hsize_t(count), d[1], d[2]};
  if (H5Sget_simple_extent_ndims(fs.id) == 0) {  // a scalar: one value
    if (H5Dread(ds.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
      throw InputError(path_ + ": cannot read " + name + " as numbers");
    return;
  }
  if (H5Sselect_hyperslab(fs.id, H5S_SELECT_SET, start, nullptr, n, nullptr) < 0)
    throw InputError(path_ + ": cannot select rows of " + name);
  Handle ms(H5Screate_simple(rank, n, nullptr), H5Sclose);
  if (H5Dread(ds.id, H5T_NATIVE_DOUBLE, ms.id, fs.id, H5P_DEFAULT, data) < 0)
    throw InputError(path_ + ": cannot read " + name + " as numbers (damaged file?)");
}

}  // namespace flexrom::core
