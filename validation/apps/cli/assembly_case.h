#pragma once
// The [assembly] table that `flexrom modes ASSEMBLY.toml` and `flexrom transient ASSEMBLY.toml`
// read (README: components, fe, spc): its reduced components, read in the order listed.
#include <string>
#include <vector>

#include "cli/case_file.h"
#include "flexrom/rom/reduced_model.h"

namespace flexrom::cli {

struct AssemblyComponents {
  std::vector<rom::ReducedModel> parts;
  std::vector<std::string> names;  // their paths (relative ones resolved against the case file)
};

// `[assembly] components = ["a.h5", ...]` of `cf` (the case file at `case_path`): at least one,
// file names, each an existing file; errors name the key and its line.
AssemblyComponents read_assembly_components(const CaseFile& cf, const std::string& case_path);

}  // namespace flexrom::cli
