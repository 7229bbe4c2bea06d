#pragma once
// What a service says on /health about the store it writes its accepted data to. A write that
// fails (a full disk, a file-size limit) makes the service degraded, naming the file and the
// error; the next write that succeeds makes it ready again. Call under the service's lock.
#include "situated/service/service.hpp"

#include <spdlog/spdlog.h>

#include <exception>
#include <string>
#include <utility>

namespace situated::service {

class StoreHealth {
 public:
  // `what`: what the store holds, plural ("samples").
  StoreHealth(const Context& ctx, std::string what) : ctx_(ctx), what_(std::move(what)) {}

  // Runs write(); rethrows its exception after saying degraded.
  template <class F>
  void write(F&& write) {
    try {
      write();
    } catch (const std::exception& e) {
      if (!failing_) ctx_.degraded(fmt::format("{} are dropped: {}", what_, e.what()));
      failing_ = true;
      throw;
    }
    if (failing_ && !ready_detail_.empty()) ctx_.ready(ready_detail_);
    failing_ = false;
  }
  // The service is ready (with this detail) unless its store is failing now.
  void ready(std::string detail) {
    ready_detail_ = std::move(detail);
    if (!failing_) ctx_.ready(ready_detail_);
  }
  bool failing() const { return failing_; }

 private:
  const Context& ctx_;
  std::string what_;
  std::string ready_detail_;
  bool failing_ = false;
};

}  // namespace situated::service
