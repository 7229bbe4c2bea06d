#pragma once
// Ctrl-C and SIGTERM for a long-running tool (situated up): the first one asks it to stop
// cleanly (the tool polls stop_requested() and shuts its services down in order); a second
// one while stopping ends it at once. The flag is the process's one piece of signal state.
namespace situated::launch {

void install_stop_signals();   // SIGINT and SIGTERM set the flag
bool stop_requested();
int stop_signal();             // the signal that set it (0: none)

}  // namespace situated::launch
