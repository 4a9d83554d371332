#include "studies/executor.hpp"

#include <fmt/format.h>
#include <sched.h>

#include <algorithm>

namespace sphield::studies {

int usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

int threads_per_worker(int workers) { return std::max(1, usable_cores() / std::max(1, workers)); }

LocalExecutor::LocalExecutor(int workers, RunnerConfig config)
    : workers_(std::max(1, workers)), config_(std::move(config)) {
  for (int i = 0; i < workers_; ++i) threads_.emplace_back([this] { work(); });
}

LocalExecutor::~LocalExecutor() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  work_ready_.notify_all();
  for (auto& t : threads_)
    t.join();  // a running case finishes first (its child must not be orphaned)
}

void LocalExecutor::submit(const CaseSpec& spec) {
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(spec);
  }
  work_ready_.notify_one();
}

std::vector<CaseResult> LocalExecutor::collect(std::chrono::milliseconds wait) {
  std::unique_lock lock(mutex_);
  result_ready_.wait_for(lock, wait, [this] { return !done_.empty(); });
  std::vector<CaseResult> out;
  out.swap(done_);
  return out;
}

int LocalExecutor::running() const {
  std::lock_guard lock(mutex_);
  return running_;
}

int LocalExecutor::queued() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(queue_.size());
}

std::string LocalExecutor::describe() const {
  return fmt::format("{} local worker{} x {} thread{}", workers_, workers_ == 1 ? "" : "s",
                     config_.threads, config_.threads == 1 ? "" : "s");
}

void LocalExecutor::work() {
  while (true) {
    CaseSpec spec;
    {
      std::unique_lock lock(mutex_);
      work_ready_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      spec = std::move(queue_.front());
      queue_.pop_front();
      ++running_;
    }
    CaseResult result = run_case(spec, config_);
    {
      std::lock_guard lock(mutex_);
      --running_;
      done_.push_back(std::move(result));
    }
    result_ready_.notify_all();
  }
}

std::vector<CaseResult> FunctionExecutor::collect(std::chrono::milliseconds /*wait*/) {
  std::vector<CaseResult> out;
  while (!queue_.empty()) {
    const CaseSpec spec = queue_.front();
    queue_.pop_front();
    CaseResult r;
    r.id = spec.id;
    r.diameter_m = spec.diameter_m;
    r.velocity_m_s = spec.velocity_m_s;
    r.angle_rad = spec.angle_rad;
    r.verdict = evaluator_(spec.diameter_m, spec.velocity_m_s, spec.angle_rad);
    r.failure_mode = r.verdict == Verdict::perforated
                         ? "perforation"
                         : (r.verdict == Verdict::failed ? "" : "none");
    if (r.verdict == Verdict::failed) r.message = "evaluator: failed";
    r.directory = "cases/" + spec.id;
    r.host = "in-process";
    evaluated_.push_back(spec.id);
    out.push_back(std::move(r));
  }
  return out;
}

std::string FunctionExecutor::describe() const {
  return fmt::format("in-process evaluator, {} diameters per round", slots_);
}

}  // namespace sphield::studies
