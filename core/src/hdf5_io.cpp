#include "flexrom/core/hdf5_io.h"

#include <hdf5.h>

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

void H5Writer::commit() {
  check(H5Fclose(file_), "close");
  file_ = -1;
  std::filesystem::rename(tmp_, path_);
  committed_ = true;
}

H5Reader::H5Reader(const std::string& path) : path_(path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) throw InputError(path + ": cannot open HDF5 file");
}

H5Reader::~H5Reader() {
  if (file_ >= 0) H5Fclose(file_);
}

bool H5Reader::exists(const std::string& name) const {
  return H5Lexists(file_, name.c_str(), H5P_DEFAULT) > 0;
}

Eigen::MatrixXd H5Reader::matrix(const std::string& name) const {
  hid_t ds = H5Dopen2(file_, name.c_str(), H5P_DEFAULT);
  if (ds < 0) throw InputError(path_ + ": dataset " + name + " not found");
  hid_t sp = H5Dget_space(ds);
  int rank = H5Sget_simple_extent_ndims(sp);
  hsize_t dims[2] = {1, 1};
  H5Sget_simple_extent_dims(sp, dims, nullptr);
  long rows = long(dims[0]), cols = rank == 2 ? long(dims[1]) : 1;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> r(rows, cols);
  check(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, r.data()), "read " + name);
  H5Sclose(sp);
  H5Dclose(ds);
  return r;
}

std::vector<long> H5Reader::integers(const std::string& name) const {
  hid_t ds = H5Dopen2(file_, name.c_str(), H5P_DEFAULT);
  if (ds < 0) throw InputError(path_ + ": dataset " + name + " not found");
  hid_t sp = H5Dget_space(ds);
  hssize_t n = H5Sget_simple_extent_npoints(sp);
  std::vector<long> v(static_cast<size_t>(n));
  check(H5Dread(ds, H5T_NATIVE_LONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + name);
  H5Sclose(sp);
  H5Dclose(ds);
  return v;
}

std::string H5Reader::string_attribute(const std::string& object, const std::string& name) const {
  hid_t at = H5Aopen_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (at < 0) throw InputError(path_ + ": attribute " + object + "/" + name + " not found");
  hid_t type = H5Aget_type(at);
  size_t n = H5Tget_size(type);
  std::string s(n, '\0');
  check(H5Aread(at, type, s.data()), "read attribute " + name);
  H5Tclose(type);
  H5Aclose(at);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

}  // namespace flexrom::core
