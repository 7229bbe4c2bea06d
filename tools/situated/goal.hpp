#pragma once
// situated goal: give the chaotic planner a goal, the sensory input p_d expected there
// (section 4.2): directly (--p), as a recorded event of a learning run (--event SEQ --sequence
// learning.json), for evaluation as a point of the workspace (--point X,Y[,YAW] --sequence F:
// goal_point.hpp), or cancel it (--cancel). Published on /goal (latched); --dry-run prints it.
namespace CLI { class App; }

namespace situated::tools {
void add_goal_command(CLI::App& app);
}  // namespace situated::tools
