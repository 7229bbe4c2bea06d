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
constexpr const char* kBinary = "situated_bench_train";
}  // namespace

void add_bench_train_command(CLI::App& bench) {
  CLI::App* cmd = bench.add_subcommand(
      "train",
      "situated_rnn's BPTT training against libtorch, one thread each, and their gradients (runs "
      "situated_bench_train with these arguments: `situated bench train --help`)");
  // Every argument, --help included, goes to situated_bench_train.
  cmd->set_help_flag();
  cmd->prefix_command();
  set_action(*cmd, [cmd]() -> int {
    std::string program;
    try {
      program = launch::find_binary(kBinary);
    } catch (const std::exception& e) {
      std::cerr << "situated bench train: " << e.what() << '\n';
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
    std::cerr << "situated bench train: cannot run " << program << ": " << std::strerror(errno) << '\n';
    return kExitFailure;
  });
}

}  // namespace situated::tools
