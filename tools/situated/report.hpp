#pragma once
// situated report: runs (or collects) every experiment of the reproduction on one workspace and
// writes OUT/report.md with its figures in OUT/figures/: each result of the paper (Table 1,
// Figs. 3, 6, 7, 8, 10, 11, 12, 13, 15) beside ours, with the command that made it, the seeds and
// the spread over them.
//
// Each experiment is a step with its own directory under --runs; a step whose result file is
// already there is collected, not run again (--rerun runs it anyway), so an interrupted report
// resumes where it stopped and the markdown can be rewritten from finished runs in seconds.
#include <cstdint>
#include <string>
#include <vector>

namespace CLI { class App; }

namespace situated::tools {

struct ReportOptions {
  std::string workspace = "paper-room";  // name (deploy/workspaces) or path
  std::string out = "runs/report";       // report.md and figures/
  std::string runs;                      // the experiments' directories ("": OUT/runs)
  std::string learn_seeds = "1..10";     // Table 1 sweeps (both recipes), Figs. 6 and 7
  std::string plan_seeds = "1..10";      // planning (CSD and steepest descent), Fig. 11
  std::string recovery_seeds = "1..3";   // Fig. 8
  std::string attractor_seeds = "1..3";  // Fig. 15, on the learned models of these seeds
  std::string trials = "49,102,193";     // dataset sizes of the learning trials (paper: 49,102,193)
  std::string planners = "csd,csd-paper,sd,random,annealing,exhaustive";  // planners of the planning study
  int tests = 10;                        // test travels per learning trial of the sweeps (paper: 10)
  int iterations = 20000;                // BPTT iterations per training run, every learning step (paper: 20000)
  int max_runs = 5;                      // training runs from fresh weights at most, every learning step
  int pairs = 10;                        // goals per planning seed
  int disturbances = 6;                  // obstacles per recovery seed
  int d2_iterations = 40000;             // CSD iterations per d2 value (paper: 40000)
  int attractor_steps = 2000;            // closed-loop steps per orbit (paper: 2000)
  int domain = -1;                       // DDS domain of every step (-1: each picks one of its own)
  std::vector<std::string> set;          // service.param=value for every step that runs that service
                                         // (wander takes only the body's: world_simulator,
                                         // sensor_driver, branch_detector)
  bool rerun = false;                    // run every step even when its result is there
  bool collect_only = false;             // never run a step: report what is there
};

// One experiment of the report: `situated <args>` writes <dir>/<result>. A result made by another
// command (its report-step.json says so) is not collected: the step runs again.
struct ReportStep {
  std::string name;               // "learn-paper", "plan-csd/seed-3", ...
  std::string dir;                // its output directory
  std::string result;             // the file whose presence means it is done (relative to dir)
  std::vector<std::string> args;  // of `situated`, without argv[0]
  std::string model;              // the checkpoint it runs on ("": it learns its own or needs none)
};

// The steps in the order they run; those on a learned model (csd, attractor) take the checkpoint
// of the same seed's improved-recipe learning run, and run after the learning steps.
std::vector<ReportStep> report_steps(const ReportOptions& o, const std::string& runs_dir);

// The report's markdown from the results of `steps` (a missing step is named as not run);
// figures are copied into out_dir/figures. Single-run figures come from the improved sweep's
// median-MSPE seed.
std::string report_markdown(const ReportOptions& o, const std::string& runs_dir, const std::vector<ReportStep>& steps,
                            const std::string& out_dir);

int run_report(const ReportOptions& o);
void add_report_command(CLI::App& app);

}  // namespace situated::tools
