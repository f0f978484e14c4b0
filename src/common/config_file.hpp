#pragma once
// A program's configuration file: YAML, as Nav2's parameter files. Nested mappings give the dotted keys of a
// ParamSchema ("control: {max_v: 0.4}" sets "control.max_v"). Unknown keys, wrong types and out-of-range
// values are errors naming the file, line and key. config_text() writes the effective configuration with
// every key, so `--print-config > my.yaml` gives a complete file to edit.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/param_schema.hpp"

namespace CLI {
class App;
}

namespace botlab {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Applies the YAML text to the schema's fields; `source` names it in errors. Throws ConfigError (every
// error found, each "source:line: ...").
void apply_config_text(const std::string& text, const std::string& source, ParamSchema& schema);
// Reads and applies a configuration file (bounded: a configuration is a small text file).
void apply_config_file(const std::string& path, ParamSchema& schema);
// The configuration as YAML: every key with its value, a comment with its doc, type and range.
std::string config_text(const ParamSchema& schema, const std::string& program);

// --config FILE, --set KEY=VALUE and --print-config on a command line. After parsing, apply(schema) loads the file and, with
// --print-config, prints the effective configuration; it returns true when the program should exit (printed).
struct ConfigFlags {
  std::string path;
  bool print = false;
  std::vector<std::string> sets;  // --set KEY=VALUE, applied after the file
  void add_to(CLI::App& app);
  // Throws ConfigError. `program` heads the printed file.
  bool apply(ParamSchema& schema, const std::string& program) const;
  // apply() for a main(): the status to exit with now (0 after --print-config; 2 after a configuration error,
  // said on stderr as "program: error"), or nothing when the program goes on.
  std::optional<int> exit_status(ParamSchema& schema, const std::string& program) const;
};

}  // namespace botlab
