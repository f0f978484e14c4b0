#include "common/config_file.hpp"

#include <iostream>
#include <map>
#include <sstream>

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include "common/text_input.hpp"

namespace botlab {
namespace {

constexpr int64_t kMaxConfigBytes = int64_t{1} << 20;  // a configuration is a page of text, not data

std::string where(const std::string& source, const YAML::Mark& m) {
  return source + ":" + std::to_string(m.line + 1) + ": ";
}

// Walks nested mappings down to scalars, setting each dotted key; collects every error.
void apply_node(const YAML::Node& node, const std::string& prefix, const std::string& source, ParamSchema& schema,
                std::vector<std::string>* errors) {
  for (const auto& kv : node) {
    const std::string name = kv.first.IsScalar() ? kv.first.Scalar() : "";
    if (name.empty()) {
      errors->push_back(where(source, kv.first.Mark()) + "a key must be a name");
      continue;
    }
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    const YAML::Node& value = kv.second;
    if (value.IsMap()) {
      apply_node(value, key, source, schema, errors);
    } else if (value.IsScalar()) {
      const std::string err = schema.set(key, value.Scalar());
      if (!err.empty()) errors->push_back(where(source, kv.first.Mark()) + err);
    } else {
      errors->push_back(where(source, kv.first.Mark()) + "'" + key + "': expected a value or a mapping");
    }
  }
}

// The keys as a tree of mappings, children in the order the schema first names them, so the file nests
// as the dotted keys do and a group never appears twice.
struct KeyNode {
  std::string name;
  const ParamSchema::Entry* entry = nullptr;  // a leaf
  std::vector<KeyNode> children;
  KeyNode& child(const std::string& n) {
    for (auto& c : children)
      if (c.name == n && c.entry == nullptr) return c;
    children.push_back({n, nullptr, {}});
    return children.back();
  }
};

void write_node(std::ostringstream& out, const KeyNode& node, int depth) {
  const std::string indent(2 * depth, ' ');
  for (const auto& c : node.children) {
    if (c.entry == nullptr) {
      out << indent << c.name << ":\n";
      write_node(out, c, depth + 1);
      continue;
    }
    std::string value = ParamSchema::value_text(*c.entry);
    const bool text = !c.entry->choices.empty() || std::holds_alternative<std::string*>(c.entry->field);
    if (text) value = "\"" + value + "\"";
    out << indent << c.name << ": " << value << "  # " << c.entry->doc << " (" << ParamSchema::type_name(*c.entry)
        << ")\n";
  }
}

void write_entries(std::ostringstream& out, const ParamSchema& schema) {
  KeyNode root;
  for (const auto& e : schema.entries()) {
    KeyNode* node = &root;
    std::size_t start = 0, dot;
    while ((dot = e.key.find('.', start)) != std::string::npos) {
      node = &node->child(e.key.substr(start, dot - start));
      start = dot + 1;
    }
    node->children.push_back({e.key.substr(start), &e, {}});
  }
  write_node(out, root, 0);
}

}  // namespace

void apply_config_text(const std::string& text, const std::string& source, ParamSchema& schema) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(where(source, e.mark) + "not YAML: " + e.msg);
  }
  if (root.IsNull()) return;  // an empty file keeps every default
  if (!root.IsMap()) throw ConfigError(source + ": a configuration is a mapping of keys to values");
  std::vector<std::string> errors;
  try {
    apply_node(root, "", source, schema, &errors);
  } catch (const YAML::Exception& e) {
    errors.push_back(where(source, e.mark) + e.msg);
  }
  if (errors.empty()) return;
  std::string all;
  for (const auto& e : errors) all += (all.empty() ? "" : "\n") + e;
  throw ConfigError(all);
}

void apply_config_file(const std::string& path, ParamSchema& schema) {
  std::string text;
  try {
    TextLimits limits;
    limits.max_total_bytes = kMaxConfigBytes;
    text = read_text_file(path, limits);
  } catch (const std::exception& e) {
    throw ConfigError(std::string("configuration ") + e.what());
  }
  apply_config_text(text, path, schema);
}

std::string config_text(const ParamSchema& schema, const std::string& program) {
  std::ostringstream out;
  out << "# " << program << " --config FILE: every key with its value; a key left out keeps its default\n";
  write_entries(out, schema);
  return out.str();
}

void ConfigFlags::add_to(CLI::App& app) {
  app.add_option("--config", path, "YAML configuration file (see --print-config for every key)")
      ->check(CLI::ExistingFile);
  app.add_flag("--print-config", print, "print the effective configuration (every key and default) and exit");
  app.add_option("--set", sets, "KEY=VALUE: set one configuration key after --config (repeatable)")
      ->type_name("KEY=VALUE");
}

bool ConfigFlags::apply(ParamSchema& schema, const std::string& program) const {
  if (!path.empty()) apply_config_file(path, schema);
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    const std::string err = eq == std::string::npos ? "expected KEY=VALUE" : schema.set(s.substr(0, eq), s.substr(eq + 1));
    if (!err.empty()) throw ConfigError("--set " + s + ": " + err);
  }
  if (print) std::cout << config_text(schema, program);
  return print;
}

std::optional<int> ConfigFlags::exit_status(ParamSchema& schema, const std::string& program) const {
  try {
    if (apply(schema, program)) return 0;
  } catch (const ConfigError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 2;
  }
  return std::nullopt;
}

}  // namespace botlab
