#pragma once
// situated experiment recovery: the disturbance experiment of section 5.1 (Fig. 8). After
// learning, the robot travels in open-loop mode; once situated, a temporary obstacle is put in
// its way after the 2nd branch (through the simulator's /obstacles) and taken away at the 4th.
// The situator's predictions against what the robot meets show it losing and regaining
// situatedness; the events from the removal to the prediction correct again and to situated
// again are measured per disturbance, over placements and seeds. The robot is held at events
// (/detector_gate) while the experiment acts, so a seed repeats. Writes DIR/recovery.json and
// figures.
#include <string>

#include "experiment_learn.hpp"

namespace CLI { class App; }

namespace situated::tools {

struct RecoveryOptions {
  LearnOptions learn;                       // the learning run first (trials default "193", recipe improved)
  int disturbances = 6;                     // obstacles per seed, one after another
  int place_after = 2;                      // events after the situated one at which the obstacle is put down
  int remove_at = 4;                        // events after the situated one at which it is taken away
  double radius = 0.25;                     // m, the obstacle is a disc
  int max_events = 40;                      // events after removal before a disturbance counts as not recovered
  bool figures = true;
};

int run_recovery(const RecoveryOptions& o);
void add_experiment_recovery_command(CLI::App& experiment);

}  // namespace situated::tools
