#include "common/param_schema.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace botlab {
namespace {

std::string range_text(const ParamRange& r) {
  std::ostringstream s;
  s << (r.min_exclusive ? "(" : "[") << r.min << ", " << r.max << "]";
  return s.str();
}

bool in_range(double v, const ParamRange& r) {
  return std::isfinite(v) && (r.min_exclusive ? v > r.min : v >= r.min) && v <= r.max;
}

// Whole text as a number: no trailing characters, no NaN or infinity.
bool parse_double(const std::string& text, double* out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool parse_int(const std::string& text, int* out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (end != text.c_str() + text.size() || errno == ERANGE || v < std::numeric_limits<int>::min() ||
      v > std::numeric_limits<int>::max())
    return false;
  *out = static_cast<int>(v);
  return true;
}

bool parse_int64(const std::string& text, int64_t* out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (end != text.c_str() + text.size() || errno == ERANGE) return false;
  *out = static_cast<int64_t>(v);
  return true;
}

bool parse_bool(const std::string& text, bool* out) {
  if (text == "true" || text == "True" || text == "TRUE") return *out = true, true;
  if (text == "false" || text == "False" || text == "FALSE") return *out = false, true;
  return false;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

ParamSchema& ParamSchema::push(Entry e) {
  if (find(e.key) != nullptr) throw std::logic_error("parameter key '" + e.key + "' is bound twice");
  entries_.push_back(std::move(e));
  return *this;
}

ParamSchema& ParamSchema::add(const std::string& key, double* field, const std::string& doc, ParamRange range) {
  return push({key, field, doc, range, {}});
}
ParamSchema& ParamSchema::add(const std::string& key, float* field, const std::string& doc, ParamRange range) {
  return push({key, field, doc, range, {}});
}
ParamSchema& ParamSchema::add(const std::string& key, int* field, const std::string& doc, ParamRange range) {
  return push({key, field, doc, range, {}});
}
ParamSchema& ParamSchema::add(const std::string& key, int64_t* field, const std::string& doc, ParamRange range) {
  return push({key, field, doc, range, {}});
}
ParamSchema& ParamSchema::add(const std::string& key, bool* field, const std::string& doc) {
  return push({key, field, doc, {}, {}});
}
ParamSchema& ParamSchema::add(const std::string& key, std::string* field, const std::string& doc,
                              std::vector<std::string> choices) {
  return push({key, field, doc, {}, std::move(choices)});
}

ParamSchema& ParamSchema::add_all(const std::string& prefix, const ParamSchema& other) {
  for (Entry e : other.entries_) {
    e.key = prefix + "." + e.key;
    push(std::move(e));
  }
  return *this;
}

const ParamSchema::Entry* ParamSchema::find(const std::string& key) const {
  for (const auto& e : entries_)
    if (e.key == key) return &e;
  return nullptr;
}

std::string ParamSchema::set(const std::string& key, const std::string& text) {
  const Entry* e = find(key);
  if (e == nullptr) return "unknown key '" + key + "'";
  const std::string bad = "'" + key + "': '" + text + "' is not ";
  if (auto* d = std::get_if<double*>(&e->field)) {
    double v = 0.0;
    if (!parse_double(text, &v)) return bad + "a number";
    if (!in_range(v, e->range)) return "'" + key + "': " + text + " is outside " + range_text(e->range);
    **d = v;
  } else if (auto* fl = std::get_if<float*>(&e->field)) {
    double v = 0.0;
    if (!parse_double(text, &v) || std::fabs(v) > std::numeric_limits<float>::max()) return bad + "a number";
    if (!in_range(v, e->range)) return "'" + key + "': " + text + " is outside " + range_text(e->range);
    **fl = static_cast<float>(v);
  } else if (auto* i = std::get_if<int*>(&e->field)) {
    int v = 0;
    if (!parse_int(text, &v)) return bad + "a whole number";
    if (!in_range(v, e->range)) return "'" + key + "': " + text + " is outside " + range_text(e->range);
    **i = v;
  } else if (auto* l = std::get_if<int64_t*>(&e->field)) {
    int64_t v = 0;
    if (!parse_int64(text, &v)) return bad + "a whole number";
    if (!in_range(static_cast<double>(v), e->range)) return "'" + key + "': " + text + " is outside " + range_text(e->range);
    **l = v;
  } else if (auto* b = std::get_if<bool*>(&e->field)) {
    bool v = false;
    if (!parse_bool(text, &v)) return bad + "true or false";
    **b = v;
  } else {
    if (!e->choices.empty() && std::find(e->choices.begin(), e->choices.end(), text) == e->choices.end())
      return bad + "one of: " + join(e->choices);
    if (auto* named = std::get_if<NamedField>(&e->field)) named->put(text);
    else *std::get<std::string*>(e->field) = text;
  }
  return "";
}

std::string ParamSchema::check() const {
  std::string errors;
  for (const auto& e : entries_) {
    double v = 0.0;
    if (auto* d = std::get_if<double*>(&e.field)) v = **d;
    else if (auto* fl = std::get_if<float*>(&e.field)) v = **fl;
    else if (auto* i = std::get_if<int*>(&e.field)) v = **i;
    else if (auto* l = std::get_if<int64_t*>(&e.field)) v = static_cast<double>(**l);
    else continue;
    if (!in_range(v, e.range))
      errors += (errors.empty() ? "" : "; ") + ("'" + e.key + "': " + value_text(e) + " is outside " +
                                                range_text(e.range));
  }
  return errors;
}

std::string ParamSchema::value_text(const Entry& e) {
  if (auto* d = std::get_if<double*>(&e.field)) {
    std::ostringstream s;
    s << std::setprecision(std::numeric_limits<double>::max_digits10 - 2) << **d;
    double back = 0.0;
    if (!parse_double(s.str(), &back) || back != **d) {  // keep the exact value when the short form loses it
      s.str("");
      s << std::setprecision(std::numeric_limits<double>::max_digits10) << **d;
    }
    return s.str();
  }
  if (auto* fl = std::get_if<float*>(&e.field)) {
    std::ostringstream s;
    s << std::setprecision(std::numeric_limits<float>::max_digits10 - 1) << **fl;
    double back = 0.0;
    if (!parse_double(s.str(), &back) || static_cast<float>(back) != **fl) {
      s.str("");
      s << std::setprecision(std::numeric_limits<float>::max_digits10) << **fl;
    }
    return s.str();
  }
  if (auto* i = std::get_if<int*>(&e.field)) return std::to_string(**i);
  if (auto* l = std::get_if<int64_t*>(&e.field)) return std::to_string(**l);
  if (auto* b = std::get_if<bool*>(&e.field)) return **b ? "true" : "false";
  if (auto* named = std::get_if<NamedField>(&e.field)) return named->get();
  return *std::get<std::string*>(e.field);
}

std::string ParamSchema::type_name(const Entry& e) {
  if (std::holds_alternative<double*>(e.field) || std::holds_alternative<float*>(e.field)) return "number";
  if (std::holds_alternative<int*>(e.field) || std::holds_alternative<int64_t*>(e.field)) return "whole number";
  if (std::holds_alternative<bool*>(e.field)) return "true/false";
  return e.choices.empty() ? "text" : "one of: " + join(e.choices);
}

}  // namespace botlab
