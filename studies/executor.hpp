#pragma once
// Where a study's cases run. The coordinator (study_driver) submits cases and collects their
// results; an executor decides where they run:
//   LocalExecutor     N worker threads on this machine, each running one case at a time as
//                     child processes (layout -> solve -> post); threads per case = max(1,
//                     cores/N).
//   FunctionExecutor  no processes: a verdict from an Evaluator (tests of the driver).
//   MpiExecutor       (studies/mpi_executor.hpp) cases spread over MPI ranks.
// The coordinator writes result.json for every collected result, so a result is durable only
// once collected.
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "studies/ballistic_search.hpp"
#include "studies/case_runner.hpp"

namespace sphield::studies {

class Executor {
 public:
  virtual ~Executor() = default;
  /// Cases it runs at once.
  [[nodiscard]] virtual int slots() const = 0;
  /// Queues a case; it starts when a slot is free, in submission order.
  virtual void submit(const CaseSpec& spec) = 0;
  /// Results finished since the last call; waits up to `wait` for the first one.
  [[nodiscard]] virtual std::vector<CaseResult> collect(std::chrono::milliseconds wait) = 0;
  [[nodiscard]] virtual int running() const = 0;
  [[nodiscard]] virtual int queued() const = 0;
  /// Threads each case's solver gets (for the log and study.json).
  [[nodiscard]] virtual int threads_per_case() const = 0;
  /// A line for the log ("2 local workers x 1 thread").
  [[nodiscard]] virtual std::string describe() const = 0;
};

/// Cores this process may run on (its CPU affinity mask, so a cgroup or taskset limit counts).
[[nodiscard]] int usable_cores();
/// Threads per case so the cores are used once: max(1, usable_cores() / workers).
[[nodiscard]] int threads_per_worker(int workers);

class LocalExecutor final : public Executor {
 public:
  /// config.threads is used as given (callers pass threads_per_worker(workers)).
  LocalExecutor(int workers, RunnerConfig config);
  ~LocalExecutor() override;
  LocalExecutor(const LocalExecutor&) = delete;
  LocalExecutor& operator=(const LocalExecutor&) = delete;

  [[nodiscard]] int slots() const override { return workers_; }
  void submit(const CaseSpec& spec) override;
  [[nodiscard]] std::vector<CaseResult> collect(std::chrono::milliseconds wait) override;
  [[nodiscard]] int running() const override;
  [[nodiscard]] int queued() const override;
  [[nodiscard]] int threads_per_case() const override { return config_.threads; }
  [[nodiscard]] std::string describe() const override;

 private:
  void work();

  int workers_;
  RunnerConfig config_;
  mutable std::mutex mutex_;
  std::condition_variable work_ready_;
  std::condition_variable result_ready_;
  std::deque<CaseSpec> queue_;
  std::vector<CaseResult> done_;
  int running_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

/// Evaluates cases in-process with an Evaluator; every case takes no time. slots() is what the
/// search was told, so rounds look the same as with that many workers.
class FunctionExecutor final : public Executor {
 public:
  FunctionExecutor(int slots, Evaluator evaluator)
      : slots_(slots), evaluator_(std::move(evaluator)) {}
  [[nodiscard]] int slots() const override { return slots_; }
  void submit(const CaseSpec& spec) override { queue_.push_back(spec); }
  [[nodiscard]] std::vector<CaseResult> collect(std::chrono::milliseconds wait) override;
  [[nodiscard]] int running() const override { return 0; }
  [[nodiscard]] int queued() const override { return static_cast<int>(queue_.size()); }
  [[nodiscard]] int threads_per_case() const override { return 1; }
  [[nodiscard]] std::string describe() const override;
  /// Cases evaluated so far, by id, in order (tests check that none runs twice).
  [[nodiscard]] const std::vector<std::string>& evaluated() const { return evaluated_; }

 private:
  int slots_;
  Evaluator evaluator_;
  std::deque<CaseSpec> queue_;
  std::vector<std::string> evaluated_;
};

}  // namespace sphield::studies
