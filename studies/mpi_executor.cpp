#include "studies/mpi_executor.hpp"

#include <fmt/format.h>
#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <deque>
#include <iostream>
#include <thread>
#include <vector>

#include "core/input_error.hpp"

namespace sphield::studies {
namespace {

constexpr int tag_job = 1;
constexpr int tag_result = 2;
constexpr int tag_stop = 3;
// Idle ranks poll instead of blocking in MPI_Probe: OpenMPI's blocking calls spin and would
// take a core from the solver running beside them.
constexpr auto poll_interval = std::chrono::milliseconds(5);

bool under_mpi_launcher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"}) {
    if (const char* s = std::getenv(v); s != nullptr && *s != '\0') return true;
  }
  return false;
}

void send_text(const std::string& text, int to, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::string receive_text(const MPI_Status& probed) {
  int count = 0;
  MPI_Get_count(&probed, MPI_CHAR, &count);
  std::string text(static_cast<std::size_t>(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return text;
}

}  // namespace

nlohmann::json to_json(const CaseSpec& s) {
  return {{"id", s.id},
          {"diameter_m", s.diameter_m},
          {"velocity_m_s", s.velocity_m_s},
          {"angle_rad", s.angle_rad},
          {"overrides", s.overrides},
          {"case_file", s.case_file.string()},
          {"rear_wall_front_m", s.rear_wall_front_m}};
}

CaseSpec case_spec_from_json(const nlohmann::json& j) {
  return {j.at("id").get<std::string>(),
          j.at("diameter_m").get<double>(),
          j.at("velocity_m_s").get<double>(),
          j.at("angle_rad").get<double>(),
          j.at("overrides").get<std::vector<std::string>>(),
          j.value("case_file", std::string()),
          j.value("rear_wall_front_m", 0.0)};
}

MpiSession::MpiSession(int& argc, char**& argv) {
  if (!under_mpi_launcher()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  initialised_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &node_size_);
  MPI_Comm_free(&node);
}

MpiSession::~MpiSession() {
  if (initialised_) MPI_Finalize();
}

void MpiSession::abort(int code) const {
  if (initialised_ && size_ > 1) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

struct MpiExecutor::State {
  const MpiSession& session;
  LocalExecutor local;  // rank 0's own slot
  std::deque<CaseSpec> queue;
  std::vector<bool> busy;  // by rank; busy[0] unused
  int remote_running = 0;
  State(const MpiSession& s, RunnerConfig config)
      : session(s), local(1, std::move(config)), busy(static_cast<std::size_t>(s.size()), false) {}

  void dispatch() {
    for (int r = 1; r < session.size() && !queue.empty(); ++r) {
      if (busy[static_cast<std::size_t>(r)]) continue;
      send_text(to_json(queue.front()).dump(), r, tag_job);
      queue.pop_front();
      busy[static_cast<std::size_t>(r)] = true;
      ++remote_running;
    }
    if (!queue.empty() && local.running() + local.queued() == 0) {
      local.submit(queue.front());
      queue.pop_front();
    }
  }
};

MpiExecutor::MpiExecutor(const MpiSession& session, RunnerConfig config)
    : state_(std::make_unique<State>(session, std::move(config))) {}

MpiExecutor::~MpiExecutor() {
  for (int r = 1; r < state_->session.size(); ++r) send_text("", r, tag_stop);
}

int MpiExecutor::slots() const { return state_->session.size(); }

void MpiExecutor::submit(const CaseSpec& spec) { state_->queue.push_back(spec); }

std::vector<CaseResult> MpiExecutor::collect(std::chrono::milliseconds wait) {
  const auto deadline = std::chrono::steady_clock::now() + wait;
  std::vector<CaseResult> results;
  while (true) {
    state_->dispatch();
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, tag_result, MPI_COMM_WORLD, &flag, &status);
    while (flag != 0) {
      const std::string text = receive_text(status);
      results.push_back(case_result_from_json(nlohmann::json::parse(text)));
      state_->busy[static_cast<std::size_t>(status.MPI_SOURCE)] = false;
      --state_->remote_running;
      MPI_Iprobe(MPI_ANY_SOURCE, tag_result, MPI_COMM_WORLD, &flag, &status);
    }
    for (auto& r : state_->local.collect(std::chrono::milliseconds(0))) {
      r.host += " rank 0";
      results.push_back(std::move(r));
    }
    if (!results.empty() || std::chrono::steady_clock::now() >= deadline) {
      state_->dispatch();  // keep freed slots busy while the driver records
      return results;
    }
    std::this_thread::sleep_for(poll_interval);
  }
}

int MpiExecutor::running() const { return state_->remote_running + state_->local.running(); }

int MpiExecutor::queued() const {
  return static_cast<int>(state_->queue.size()) + state_->local.queued();
}

int MpiExecutor::threads_per_case() const { return state_->local.threads_per_case(); }

std::string MpiExecutor::describe() const {
  return fmt::format(
      "{} MPI ranks (rank 0 coordinates and runs cases too), {} thread(s) per case on rank 0",
      state_->session.size(), state_->local.threads_per_case());
}

void run_mpi_worker(const MpiSession& session, const RunnerConfig& config) {
  while (true) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (flag == 0) {
      std::this_thread::sleep_for(poll_interval);
      continue;
    }
    const std::string text = receive_text(status);
    if (status.MPI_TAG == tag_stop) return;
    CaseSpec spec;
    try {
      spec = case_spec_from_json(nlohmann::json::parse(text));
    } catch (const std::exception& e) {
      // The coordinator's message is unreadable: no result can name its case, and the study
      // would wait for it forever. Stop the whole job, saying why.
      std::cerr << core::one_line(
                       fmt::format("error: worker rank {}: unreadable case from rank 0: {}",
                                   session.rank(), e.what()))
                << std::endl;
      session.abort(1);
    }
    CaseResult r;
    try {
      r = run_case(spec, config);
    } catch (const std::exception& e) {
      // A failure outside the case's own stages (e.g. its directory on a full disk): the case is
      // reported failed, with the reason, and the study goes on.
      r = CaseResult{};
      r.id = spec.id;
      r.diameter_m = spec.diameter_m;
      r.velocity_m_s = spec.velocity_m_s;
      r.angle_rad = spec.angle_rad;
      r.threads = config.threads;
      r.verdict = Verdict::failed;
      r.message = std::string("worker failed: ") + e.what();
    }
    r.host += fmt::format(" rank {}", session.rank());
    send_text(to_json(r).dump(), 0, tag_result);
  }
}

int case_threads(std::optional<int> requested, const MpiSession& mpi, int workers) {
  if (requested) return *requested;
  if (mpi.distributed()) {
    const bool bound = usable_cores() < static_cast<int>(std::thread::hardware_concurrency());
    return bound ? usable_cores() : threads_per_worker(mpi.ranks_on_node());
  }
  return threads_per_worker(workers);
}

}  // namespace sphield::studies
