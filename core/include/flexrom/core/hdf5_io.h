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

 private:
  std::string path_;
  long file_ = -1;
};

}  // namespace flexrom::core
