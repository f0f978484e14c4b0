#pragma once
// A parameter struct described by name: each field bound to a dotted key ("control.max_v"), with its doc line
// and its valid range, beside the struct it describes (as Cartographer validates options beside the class).
// The schema is format-free: common/config_file.hpp reads and writes it as YAML, and nothing here touches a file.
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace botlab {

// The closed range [min, max]; min_exclusive makes it (min, max].
struct ParamRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
};
inline ParamRange positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
inline ParamRange non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false}; }
inline ParamRange between(double lo, double hi) { return {lo, hi, false}; }

class ParamSchema {
 public:
  // An enumeration field, written by name: reads the field's name and sets the field from a name in `choices`.
  struct NamedField {
    std::function<std::string()> get;
    std::function<void(const std::string&)> put;
  };
  using Field = std::variant<double*, float*, int*, int64_t*, bool*, std::string*, NamedField>;
  struct Entry {
    std::string key;
    Field field;
    std::string doc;
    ParamRange range;
    std::vector<std::string> choices;  // for text fields: the allowed values (empty: any)
  };

  // Binds `key` to a field; the field's value now is its default. Keys are unique.
  ParamSchema& add(const std::string& key, double* field, const std::string& doc, ParamRange range = {});
  ParamSchema& add(const std::string& key, float* field, const std::string& doc, ParamRange range = {});
  ParamSchema& add(const std::string& key, int* field, const std::string& doc, ParamRange range = {});
  ParamSchema& add(const std::string& key, int64_t* field, const std::string& doc, ParamRange range = {});
  ParamSchema& add(const std::string& key, bool* field, const std::string& doc);
  ParamSchema& add(const std::string& key, std::string* field, const std::string& doc,
                   std::vector<std::string> choices = {});
  // Binds `key` to an enumeration field written by the names of its values (`names`: each value once).
  template <class E>
  ParamSchema& add_named(const std::string& key, E* field, const std::string& doc,
                         std::vector<std::pair<std::string, E>> names);
  // Every entry of `other` under "prefix." (a nested struct's own schema).
  ParamSchema& add_all(const std::string& prefix, const ParamSchema& other);

  // Sets `key` from its text as written in a configuration file. Returns "" or an error naming the key: an
  // unknown key, text that is not a value of the field's type, or a value outside its range or choices.
  std::string set(const std::string& key, const std::string& text);
  // The errors of every current value against its range (""), e.g. after a program changed a field.
  std::string check() const;

  const std::vector<Entry>& entries() const { return entries_; }
  const Entry* find(const std::string& key) const;
  // The value as a configuration file writes it (round-trips through set()).
  static std::string value_text(const Entry& e);
  static std::string type_name(const Entry& e);

 private:
  ParamSchema& push(Entry e);
  std::vector<Entry> entries_;
};

template <class E>
ParamSchema& ParamSchema::add_named(const std::string& key, E* field, const std::string& doc,
                                   std::vector<std::pair<std::string, E>> names) {
  std::vector<std::string> choices;
  for (const auto& n : names) choices.push_back(n.first);
  NamedField named{[field, names] {
                     for (const auto& n : names)
                       if (n.second == *field) return n.first;
                     return std::string("?");
                   },
                   [field, names](const std::string& name) {
                     for (const auto& n : names)
                       if (n.first == name) *field = n.second;
                   }};
  return push({key, std::move(named), doc, {}, std::move(choices)});
}

}  // namespace botlab
