#pragma once
// What every subcommand file of `situated` shares.
//
// A subcommand file foo.cpp/.hpp exposes `void add_foo_command(CLI::App& app)`, which adds the
// subcommand with its options and sets its action with set_action(); main.cpp calls it.

#include <CLI/CLI.hpp>

#include <dds/dds.h>

#include "situated/dds/config.hpp"

#include <functional>
#include <string>
#include <utility>

namespace situated::tools {

// Makes f the subcommand's action; its return value becomes the exit status of `situated`.
inline void set_action(CLI::App& subcommand, std::function<int()> f) {
  subcommand.callback([f = std::move(f)] {
    if (const int status = f(); status != 0) throw CLI::RuntimeError(status);
  });
}

// A group of subcommands (`situated experiment wander`, `situated bench pipeline`): returns
// the group, to pass to the add_*_command functions of its members.
inline CLI::App& add_group(CLI::App& app, const std::string& name, const std::string& description) {
  CLI::App* group = app.add_subcommand(name, description);
  group->require_subcommand(1);
  return *group;
}

// The common --domain option: default 0, or the environment variable SITUATED_DOMAIN.
inline CLI::Option* add_domain_option(CLI::App& subcommand, dds_domainid_t& domain) {
  return subcommand
      .add_option("--domain", domain, "DDS domain id (default 0, or $SITUATED_DOMAIN)")
      ->envname("SITUATED_DOMAIN")
      ->check(CLI::Range(0u, dds::kMaxLoopbackDomain));
}

// Exit statuses shared by the subcommands.
inline constexpr int kExitFailure = 1;      // runtime failure: timeout, DDS error, ...
inline constexpr int kExitUsage = 2;        // bad arguments: unknown topic, ...
inline constexpr int kExitInterrupted = 130;  // SIGINT/SIGTERM before the work was done

}  // namespace situated::tools
