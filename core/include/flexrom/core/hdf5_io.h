#pragma once
// Minimal HDF5 writer/reader for flexrom results. Files are written to "<path>.tmp" and renamed
// on commit(), so an interrupted run never leaves a truncated file that looks complete.
// Matrices are stored row-major as HDF5 expects: dataset shape (rows, cols).
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace flexrom::core {

class H5Writer {
 public:
  explicit H5Writer(const std::string& path);
  ~H5Writer();  // closes and removes the temporary file if commit() was not called
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  void group(const std::string& name);
  void write(const std::string& name, const Eigen::VectorXd& v);
  void write(const std::string& name, const Eigen::MatrixXd& m);
  void write(const std::string& name, const std::vector<long>& v);
  void attribute(const std::string& object, const std::string& name, const std::string& value);
  void attribute(const std::string& object, const std::string& name, double value);
  void attribute(const std::string& object, const std::string& name, long value);

  // Chunked double datasets written in blocks along the first dimension (time steps), so that a
  // long history never has to be in memory at once. `dims` has 1 to 3 entries; `chunk_first` is
  // the chunk extent along the first dimension (the other dimensions are chunked whole).
  void create_chunked(const std::string& name, const std::vector<long>& dims, long chunk_first);
  // Writes rows [first, first + count) of the first dimension from `data`, laid out row-major
  // (C order) with the remaining dimensions as created: count * dims[1] * dims[2] doubles.
  void write_block(const std::string& name, long first, long count, const double* data);
  void commit();

 private:
  std::string path_, tmp_;
  long file_ = -1;
  bool committed_ = false;
};

class H5Reader {
 public:
  explicit H5Reader(const std::string& path);
  ~H5Reader();
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;
  bool exists(const std::string& name) const;
  Eigen::MatrixXd matrix(const std::string& name) const;  // 1-D datasets come back as a column
  std::vector<long> integers(const std::string& name) const;
  std::string string_attribute(const std::string& object, const std::string& name) const;
  double double_attribute(const std::string& object, const std::string& name) const;
  bool has_attribute(const std::string& object, const std::string& name) const;
  // Extent of a dataset, one entry per dimension (InputError if it does not exist).
  std::vector<long> dims(const std::string& name) const;
  // Names of the links in a group, in HDF5's name order.
  std::vector<std::string> children(const std::string& group) const;
  // Reads rows [first, first + count) of the first dimension of a double dataset (a hyperslab;
  // the rest of the file is not touched) into `data`, row-major: count * dims[1] * dims[2].
  void read_block(const std::string& name, long first, long count, double* data) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  long file_ = -1;
};

}  // namespace flexrom::core
