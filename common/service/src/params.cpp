#include "situated/service/params.hpp"

#include <cctype>

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace situated::service {

namespace {
template <class T>
T parse_number(const std::string& text, const std::string& where) {
  T v{};
  const char* b = text.data();
  const char* e = b + text.size();
  auto [ptr, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || ptr != e) throw ConfigError(where + ": expected a number, got '" + text + "'");
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(v)) throw ConfigError(where + ": must be finite, got '" + text + "'");
  }
  return v;
}
// Shortest text that reads back to the same double (0.3, not 0.29999999999999999).
std::string format_double(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
}  // namespace

void Params::add_entry(const std::string& name, Entry e) {
  if (entries_.count(name)) throw std::logic_error("parameter declared twice: " + name);
  entries_.emplace(name, std::move(e));
  order_.push_back(name);
}

void Params::add(const std::string& name, double* f, const std::string& help) {
  add_entry(name, {help, "float", [f](const std::string& t, const std::string& w) { *f = parse_number<double>(t, w); },
                   [f] { return format_double(*f); }});
}
void Params::add(const std::string& name, int* f, const std::string& help) {
  add_entry(name, {help, "int", [f](const std::string& t, const std::string& w) { *f = parse_number<int>(t, w); },
                   [f] { return std::to_string(*f); }});
}
void Params::add(const std::string& name, uint32_t* f, const std::string& help) {
  add_entry(name, {help, "uint", [f](const std::string& t, const std::string& w) { *f = parse_number<uint32_t>(t, w); },
                   [f] { return std::to_string(*f); }});
}
void Params::add(const std::string& name, uint64_t* f, const std::string& help) {
  add_entry(name, {help, "uint", [f](const std::string& t, const std::string& w) { *f = parse_number<uint64_t>(t, w); },
                   [f] { return std::to_string(*f); }});
}
void Params::add(const std::string& name, bool* f, const std::string& help) {
  add_entry(name, {help, "bool",
                   [f](const std::string& t, const std::string& w) {
                     if (t == "true" || t == "1" || t == "on" || t == "yes") *f = true;
                     else if (t == "false" || t == "0" || t == "off" || t == "no") *f = false;
                     else throw ConfigError(w + ": expected true or false, got '" + t + "'");
                   },
                   [f] { return std::string(*f ? "true" : "false"); }});
}
void Params::add(const std::string& name, std::string* f, const std::string& help) {
  add_entry(name, {help, "text", [f](const std::string& t, const std::string&) { *f = t; }, [f] { return *f; }});
}

void Params::load_node(const YAML::Node& node, const std::string& prefix, const std::string& file) {
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) {
      const std::string where = prefix.empty() ? "at the top" : "under '" + prefix.substr(0, prefix.size() - 1) + "'";
      throw ConfigError(file + ": line " + std::to_string(kv.first.Mark().line + 1) + ": a key " + where +
                        " is not a parameter name (a list or a map used as a key)");
    }
    const std::string key = prefix + kv.first.Scalar();
    const YAML::Node& v = kv.second;
    if (v.IsMap()) {
      load_node(v, key + ".", file);
      continue;
    }
    if (!v.IsScalar()) {
      if (entries_.count(key) == 0) throw ConfigError(file + ": unknown parameter '" + key + "'");
      throw ConfigError(file + ": parameter '" + key + "' must be a single value");
    }
    set(key, v.Scalar(), file);
  }
}

void Params::load_yaml_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open config file");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": not valid YAML: " + e.what());
  }
  if (root.IsNull()) return;
  if (!root.IsMap()) throw ConfigError(path + ": the config must be a map of parameters");
  load_node(root, "", path);
}

void Params::add_flags(CLI::App& app) {
  for (const std::string& name : order_) {
    const Entry& e = entries_.at(name);
    std::string type = e.type;
    for (char& ch : type) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    app.add_option_function<std::string>("--" + name, [this, name](const std::string& v) { cli_values_[name] = v; },
                                         e.help + " [" + e.type + ", default " + e.get() + "]")
        ->type_name(type)
        ->group("Parameters");
  }
}

void Params::apply_cli() {
  for (const auto& [name, text] : cli_values_) entries_.at(name).set(text, "flag --" + name);
}

void Params::set(const std::string& name, const std::string& text, const std::string& where) {
  auto it = entries_.find(name);
  if (it == entries_.end()) throw ConfigError(where + ": unknown parameter '" + name + "'");
  it->second.set(text, where + ": parameter '" + name + "'");
}

std::string Params::to_yaml() const {
  std::ostringstream os;
  for (const std::string& name : order_) {
    const Entry& e = entries_.at(name);
    const std::string v = e.get();
    // An empty text must read back as empty, not as YAML's null.
    os << name << ": " << (v.empty() && e.type == "text" ? "\"\"" : v) << "  # " << e.help << "\n";
  }
  return os.str();
}

std::vector<std::string> Params::names() const { return order_; }

}  // namespace situated::service
