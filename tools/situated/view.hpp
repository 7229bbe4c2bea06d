#pragma once
// `situated view`: the project's DDS topics live over the Foxglove WebSocket protocol, and a
// page of its own on the same port (see view.cpp).

#include <CLI/CLI.hpp>

namespace situated::tools {

void add_view_command(CLI::App& app);

}  // namespace situated::tools
