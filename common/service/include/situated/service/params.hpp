#pragma once
// Declared parameters of a service: each one has a name ("robot.radius"), a help text with its
// unit, a default (the field's value when declared), and is set from the service's YAML config
// file and then from a command-line flag of the same name (--robot.radius 0.2).
#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace CLI { class App; }
namespace YAML { class Node; }

namespace situated::service {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Params {
 public:
  void add(const std::string& name, double* field, const std::string& help);
  void add(const std::string& name, int* field, const std::string& help);
  void add(const std::string& name, uint32_t* field, const std::string& help);
  void add(const std::string& name, uint64_t* field, const std::string& help);
  void add(const std::string& name, bool* field, const std::string& help);
  void add(const std::string& name, std::string* field, const std::string& help);

  // Sets parameters from a YAML file: nested maps or dotted keys. Unknown keys, wrong types
  // and unreadable files throw ConfigError naming the file and the key.
  void load_yaml_file(const std::string& path);
  // Registers one flag per parameter; values given on the command line are kept as text
  // and applied by apply_cli() (after the config file, so flags win).
  void add_flags(CLI::App& app);
  void apply_cli();
  // Sets one parameter from its text; unknown names and bad values throw ConfigError naming
  // `where` (e.g. "--set sensor_driver.profile.tie_margin").
  void set(const std::string& name, const std::string& text, const std::string& where);
  // The effective configuration as YAML (for --print-config and run records).
  std::string to_yaml() const;
  std::vector<std::string> names() const;

 private:
  struct Entry {
    std::string help;
    std::string type;
    std::function<void(const std::string& text, const std::string& where)> set;
    std::function<std::string()> get;
  };
  void add_entry(const std::string& name, Entry e);
  void load_node(const YAML::Node& node, const std::string& prefix, const std::string& file);

  std::map<std::string, Entry> entries_;
  std::vector<std::string> order_;
  std::map<std::string, std::string> cli_values_;
};

}  // namespace situated::service
