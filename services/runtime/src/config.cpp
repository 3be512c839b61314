#include "mc/runtime/config.hpp"

#include <filesystem>
#include <set>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#ifndef MC_CONFIG_DIR
#define MC_CONFIG_DIR "config"
#endif

namespace mc::rt {
namespace {

const char* type_name(const ConfigValue& v) {
  switch (v.index()) {
    case 0: return "a boolean";
    case 1: return "an integer";
    case 2: return "a number";
    case 3: return "a string";
    case 4: return "a list of numbers";
    default: return "a list of strings";
  }
}

std::string to_text(const ConfigValue& v) {
  std::ostringstream s;
  struct Visitor {
    std::ostringstream& s;
    void operator()(bool b) const { s << (b ? "true" : "false"); }
    void operator()(int64_t i) const { s << i; }
    void operator()(double d) const { s << d; }
    void operator()(const std::string& t) const { s << '"' << t << '"'; }
    void operator()(const std::vector<double>& l) const {
      s << '[';
      for (size_t i = 0; i < l.size(); ++i) s << (i ? ", " : "") << l[i];
      s << ']';
    }
    void operator()(const std::vector<std::string>& l) const {
      s << '[';
      for (size_t i = 0; i < l.size(); ++i) s << (i ? ", " : "") << l[i];
      s << ']';
    }
  };
  std::visit(Visitor{s}, v);
  return s.str();
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string suggestion(const ConfigSchema& schema, const std::string& key) {
  const ConfigKey* best = nullptr;
  size_t best_d = 3;  // only close misspellings
  for (const auto& k : schema.keys()) {
    const size_t d = edit_distance(k.key, key);
    if (d < best_d) best_d = d, best = &k;
  }
  return best ? " (did you mean '" + best->key + "'?)" : "";
}

void check_bounds(const ConfigKey& k, double v, const std::string& where) {
  if (!std::isfinite(v)) throw ConfigError(where + "key '" + k.key + "': value is not finite");
  if (k.min && v < *k.min)
    throw ConfigError(where + "key '" + k.key + "': " + to_text(v) + " is below the minimum " + to_text(*k.min));
  if (k.max && v > *k.max)
    throw ConfigError(where + "key '" + k.key + "': " + to_text(v) + " is above the maximum " + to_text(*k.max));
}

std::string got(const YAML::Node& n) {
  if (n.IsScalar()) return ", got '" + n.Scalar() + "'";
  return n.IsSequence() ? ", got a list" : ", got a map";
}

// node.as<T>() with a ConfigError naming the key and the offending value.
template <class T>
T scalar_as(const YAML::Node& n, const std::string& wrong) {
  if (!n.IsScalar()) throw ConfigError(wrong + got(n));
  try {
    return n.as<T>();
  } catch (const YAML::BadConversion&) {
    throw ConfigError(wrong + got(n));
  }
}

ConfigValue convert(const ConfigKey& k, const YAML::Node& node, const std::string& where) {
  const std::string wrong = where + "key '" + k.key + "': expected " + type_name(k.default_value);
  if (node.IsNull()) throw ConfigError(where + "key '" + k.key + "' has no value");
  switch (k.default_value.index()) {
    case 0: return scalar_as<bool>(node, wrong);
    case 1: {
      const auto v = scalar_as<int64_t>(node, wrong);
      check_bounds(k, static_cast<double>(v), where);
      return v;
    }
    case 2: {
      const auto v = scalar_as<double>(node, wrong);
      check_bounds(k, v, where);
      return v;
    }
    case 3: return scalar_as<std::string>(node, wrong);
    case 4: {
      if (!node.IsSequence()) throw ConfigError(wrong + got(node));
      std::vector<double> out;
      for (const auto& e : node) {
        out.push_back(scalar_as<double>(e, wrong));
        check_bounds(k, out.back(), where);
      }
      return out;
    }
    default: {
      if (!node.IsSequence()) throw ConfigError(wrong + got(node));
      std::vector<std::string> out;
      for (const auto& e : node) out.push_back(scalar_as<std::string>(e, wrong));
      return out;
    }
  }
}

bool is_prefix_of_some_key(const ConfigSchema& schema, const std::string& prefix) {
  return std::any_of(schema.keys().begin(), schema.keys().end(),
                     [&](const ConfigKey& k) { return k.key.rfind(prefix + ".", 0) == 0; });
}

std::string directory_of(const std::string& file) {
  const auto slash = file.find_last_of('/');
  return slash == std::string::npos ? "." : file.substr(0, slash);
}

}  // namespace

ConfigSchema& ConfigSchema::add(std::string key, ConfigValue default_value, std::string doc, std::optional<double> min,
                                std::optional<double> max) {
  if (find(key)) throw ConfigError("config key '" + key + "' declared twice");
  keys_.push_back({std::move(key), std::move(default_value), std::move(doc), min, max});
  return *this;
}

const ConfigKey* ConfigSchema::find(const std::string& key) const {
  for (const auto& k : keys_)
    if (k.key == key) return &k;
  return nullptr;
}

std::string ConfigSchema::describe() const {
  std::ostringstream s;
  for (const auto& k : keys_) {
    s << "  " << k.key << " (" << type_name(k.default_value) << ", default " << to_text(k.default_value);
    if (k.min) s << ", min " << *k.min;
    if (k.max) s << ", max " << *k.max;
    s << "): " << k.doc << "\n";
  }
  return s.str();
}

Config::Config(const ConfigSchema& schema) {
  for (const auto& k : schema.keys()) entries_.push_back({k.key, k.default_value, false});
}

const Config::Entry& Config::entry(const std::string& key) const {
  for (const auto& e : entries_)
    if (e.key == key) return e;
  throw ConfigError("config key '" + key + "' is not declared in the service's schema");
}

std::string Config::path(const std::string& key) const {
  const Entry& e = entry(key);
  const std::string& p = get<std::string>(key);
  if (p.empty() || p[0] == '/') return p;
  const std::string base = e.from_file ? base_dir_ : default_config_dir();
  return std::filesystem::path(base + "/" + p).lexically_normal().string();
}

std::string default_config_dir() {
  const char* env = std::getenv("MC_CONFIG_DIR");
  return env && *env ? env : MC_CONFIG_DIR;
}

Config parse_config(const ConfigSchema& schema, const std::string& yaml_text, const std::string& origin) {
  const std::string where = origin + ": ";
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(where + "invalid YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  Config config(schema);
  config.source_ = origin;
  config.base_dir_ = directory_of(origin);
  if (root.IsNull()) return config;  // an empty file: all defaults
  if (!root.IsMap()) throw ConfigError(where + "the top level must be a map of keys");

  // Depth-first over nested maps; dotted keys address leaves.
  std::vector<std::pair<std::string, YAML::Node>> stack{{"", root}};
  std::set<std::string> seen;  // YAML says map keys are unique; yaml-cpp keeps both of a duplicate
  while (!stack.empty()) {
    auto [prefix, node] = stack.back();
    stack.pop_back();
    for (const auto& kv : node) {
      const std::string key = (prefix.empty() ? "" : prefix + ".") + kv.first.as<std::string>();
      if (!seen.insert(key).second)
        throw ConfigError(where + "duplicate key '" + key + "' at line " + std::to_string(kv.first.Mark().line + 1));
      if (const ConfigKey* k = schema.find(key)) {
        for (auto& e : config.entries_)
          if (e.key == key) e.value = convert(*k, kv.second, where), e.from_file = true;
      } else if (kv.second.IsMap() && is_prefix_of_some_key(schema, key)) {
        stack.emplace_back(key, kv.second);
      } else {
        throw ConfigError(where + "unknown key '" + key + "'" + suggestion(schema, key));
      }
    }
  }
  return config;
}

Config load_config(const ConfigSchema& schema, const std::string& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw ConfigError(file + ": a directory, not a config file");
  std::ifstream in(file);
  if (!in) throw ConfigError(file + ": cannot open the config file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_config(schema, text.str(), file);
}

}  // namespace mc::rt
