#pragma once
// When a supervised process that died is started again: exponential backoff, reset once it has
// run long enough, and a budget after which the supervisor gives up. Pure arithmetic on
// seconds (the caller supplies the clock), so it is tested without processes.
namespace situated::launch {

struct RestartPolicy {
  double initial_backoff = 1.0;   // s, wait before the first restart
  double factor = 2.0;            // each further restart waits this much longer
  double max_backoff = 30.0;      // s, longest wait
  double stable_after = 60.0;     // s, a process that ran this long starts again from initial_backoff
  int max_restarts = 5;           // restarts in a row (without a stable run) before giving up; 0: never
  double hang_after = 10.0;       // s without a heartbeat after which a running process counts as hung
                                  // and is killed, then restarted as a dead one; 0: never
};
RestartPolicy default_restart_policy();
void validate(const RestartPolicy& p);  // throws std::invalid_argument naming the field

class RestartTracker {
 public:
  explicit RestartTracker(const RestartPolicy& p);
  // The process started at `now` (s).
  void started(double now);
  // It died at `now`: the time at which to start it again, or a negative value to give up.
  double died(double now);
  int restarts_in_a_row() const { return in_a_row_; }
  int restarts() const { return total_; }

 private:
  RestartPolicy policy_;
  double started_at_ = 0.0;
  double backoff_ = 0.0;
  int in_a_row_ = 0;
  int total_ = 0;
};

}  // namespace situated::launch
