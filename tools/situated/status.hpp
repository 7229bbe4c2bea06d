#pragma once
// situated status: one line per running service from /health, with the word `ready` for a
// ready one; stale services (no heartbeat for three periods) are marked lost.
namespace CLI { class App; }

namespace situated::tools {
void add_status_command(CLI::App& app);
}  // namespace situated::tools
