#include "bench_train.hpp"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "command.hpp"
#include "situated/launch/process.hpp"

namespace situated::tools {

namespace {
// `situated bench NAME ARGS...` runs `BINARY ARGS...` in its place.
void add_external(CLI::App& bench, const std::string& name, const std::string& binary, const std::string& what) {
  CLI::App* cmd = bench.add_subcommand(name, what + " (runs " + binary + " with these arguments: `situated bench " +
                                                 name + " --help`)");
  // Every argument, --help included, goes to the program.
  cmd->set_help_flag();
  cmd->prefix_command();
  cmd->fallthrough(false);  // its options are the program's, not the parent's (the root app falls through)
  cmd->allow_extras();
  set_action(*cmd, [cmd, name, binary]() -> int {
    std::string program;
    try {
      program = launch::find_binary(binary);
    } catch (const std::exception& e) {
      std::cerr << "situated bench " << name << ": " << e.what() << '\n';
      return kExitFailure;
    }
    std::vector<std::string> args{program};
    for (const std::string& a : cmd->remaining()) args.push_back(a);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::cout.flush();
    std::cerr.flush();
    ::execv(program.c_str(), argv.data());  // returns only on failure; else its exit code is ours
    std::cerr << "situated bench " << name << ": cannot run " << program << ": " << std::strerror(errno) << '\n';
    return kExitFailure;
  });
}
}  // namespace

void add_bench_train_command(CLI::App& bench) {
  add_external(bench, "train", "situated_bench_train",
               "situated_rnn's BPTT training against libtorch, one thread each, and their gradients");
}

void add_bench_plan_command(CLI::App& bench) {
  add_external(bench, "plan", "situated_bench_plan",
               "one 2,500-iteration CSD plan and the whole d2 study, against plain model steps");
}

}  // namespace situated::tools
