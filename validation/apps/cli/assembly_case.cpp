#include "cli/assembly_case.h"

#include <fmt/format.h>

#include <filesystem>

#include "flexrom/core/errors.h"

namespace flexrom::cli {

AssemblyComponents read_assembly_components(const CaseFile& cf, const std::string& case_path) {
  AssemblyComponents a;
  const toml::array* list = cf.root()["assembly"]["components"].as_array();
  if (!list || list->empty()) throw InputError(cf.where("assembly", "components") + ": give at least one reduced model");
  for (const auto& e : *list) {
    if (!e.is_string()) throw InputError(cf.where("assembly", "components") + ": must be file names");
    std::filesystem::path p(*e.value<std::string>());
    if (p.is_relative()) p = std::filesystem::path(case_path).parent_path() / p;
    if (!std::filesystem::is_regular_file(p))
      throw InputError(fmt::format("{}: {}: no such file", cf.where("assembly", "components"), p.string()));
    a.parts.push_back(rom::read_reduced_model(p.string()));
    a.names.push_back(p.string());
  }
  return a;
}

}  // namespace flexrom::cli
