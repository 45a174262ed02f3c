#pragma once
// A TOML case file (toml++) checked against a schema: every table and key must be a known one, so
// that a typo is an error naming the file and line. Values come with their location in errors.
#include "cli/toml_parser.h"

#include <filesystem>
#include <map>
#include <set>
#include <string>

namespace flexrom::cli {

class CaseFile {
 public:
  using Schema = std::map<std::string, std::set<std::string>>;  // table -> keys
  CaseFile(const std::string& path, const Schema& schema);
  bool has(const std::string& table) const { return root_[table].is_table(); }
  bool has(const std::string& table, const std::string& key) const { return bool(root_[table][key].node()); }
  // "case.toml:12: [table] key"
  std::string where(const std::string& table, const std::string& key) const;
  double number(const std::string& table, const std::string& key, double fallback) const;
  long integer(const std::string& table, const std::string& key, long fallback) const;
  std::string string(const std::string& table, const std::string& key, const std::string& fallback = "") const;
  // A path relative to the case file's folder (required).
  std::string file(const std::string& table, const std::string& key) const;
  bool boolean(const std::string& table, const std::string& key, bool fallback) const;
  // An id list given as a TOML array of integers or as a string ("1,5,10:20" or "21/123").
  std::string id_list(const std::string& table, const std::string& key) const;
  const toml::table& root() const { return root_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::filesystem::path dir_;
  toml::table root_;
};

}  // namespace flexrom::cli
