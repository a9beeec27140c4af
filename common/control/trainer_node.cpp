#include "control/trainer_node.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>
#include <filesystem>
#include <sstream>

#include <spdlog/spdlog.h>

#include "learn/model_file.hpp"
#include "learn/sha256.hpp"
#include "learn/training.hpp"

namespace softloop::control {

namespace fs = std::filesystem;

TrainerNode::TrainerNode(TendonRange range, TrainerNodeOptions options)
    : range_(std::move(range)),
      options_(std::move(options)),
      signal_(range_.size(), range_.tension_min, range_.tension_max,
              [&] {
                learn::BabblingOptions b = options_.babbling;
                b.horizon_s = std::max(b.horizon_s, options_.babble_duration_s + 1.0);
                return b;
              }(),
              options_.seed),
      grid_(cosim::RateGrid::from_hz(options_.rate_hz, "trainer rate")),
      n_samples_(std::llround(options_.babble_duration_s * options_.rate_hz)),
      data_(1.0 / options_.rate_hz, range_.tension_min, range_.tension_max, [&] {
        std::ostringstream src;
        src << "softloop-trainer over DDS: babbling " << options_.babble_duration_s << " s at " << options_.rate_hz
            << " Hz, seed " << options_.seed << ", x_i = newest PoseMeasurement delivered at <= t_i";
        return src.str();
      }()),
      tau_scratch_(range_.size()) {
  validate(range_);
  if (n_samples_ < 2) {
    throw std::invalid_argument("trainer: babble duration " + std::to_string(options_.babble_duration_s) +
                                " s at " + std::to_string(options_.rate_hz) + " Hz gives fewer than 2 samples");
  }
  if (options_.latency_ns < 0) throw std::invalid_argument("trainer latency < 0");
}

cosim::ParticipantOptions TrainerNode::participant_options(const std::string& robot_id) {
  cosim::ParticipantOptions o;
  o.robot_id = robot_id;
  o.name = "trainer";
  o.stage = 2;
  o.inputs = {cosim::DataTopic::pose_measurement};
  o.outputs = {cosim::DataTopic::tendon_command, cosim::DataTopic::model_update};
  return o;
}

// tau_i = B(t_i) into tau_scratch_, inside the ranges by construction; clamped anyway against rounding
void TrainerNode::babbling_tension(cosim::SimTime t_i) {
  signal_.at(cosim::to_seconds(t_i), tau_scratch_);
  clamp(range_, tau_scratch_);
}

// Step k = [t_k, t_k + h):
//  1. every instant t_i <= t_k not recorded yet: (x_i, tau_i), x_i the newest pose delivered at <= t_i (every pose
//     delivered at <= t_k has arrived by step k);
//  2. every babbling command due (t_i + L) before t_k + h: published, stamped t_i + L. With h = T that is the
//     command of t_k; with h > T (a TRAIN phase's longer step) the step's commands go out before its states are
//     integrated, which babbling allows: B(t) does not depend on what is measured.
void TrainerNode::on_step(const cosim::StepInputs& in, cosim::StepOutputs& out) {
  for (const auto& p : in.poses) poses_.push_back({p.delivery_time_ns, p.position});  // by delivery time
  while (next_record_ < n_samples_ && grid_.time_of(next_record_) <= in.t) {
    const cosim::SimTime t_i = grid_.time_of(next_record_);
    while (!poses_.empty() && poses_.front().delivery_time_ns <= t_i) {
      x_latest_ = poses_.front().position;
      x_used_ = false;
      poses_.pop_front();
    }
    if (x_latest_) {
      babbling_tension(t_i);
      data_.add(tau_scratch_, Eigen::Vector3d((*x_latest_)[0], (*x_latest_)[1], (*x_latest_)[2]));
      if (x_used_) ++counters_.stale_samples;
      x_used_ = true;
      ++counters_.samples_recorded;
    } else {
      ++counters_.samples_skipped;
    }
    ++next_record_;
  }
  const cosim::SimTime end = in.t + std::max<cosim::SimTime>(in.step_ns, 1);
  while (next_command_ < n_samples_ && grid_.time_of(next_command_) + options_.latency_ns < end) {
    const cosim::SimTime t_i = grid_.time_of(next_command_);
    babbling_tension(t_i);
    pending_.push(t_i + options_.latency_ns, std::vector<double>(tau_scratch_.data(), tau_scratch_.data() + tau_scratch_.size()));
    ++next_command_;
  }
  counters_.commands_published += pending_.publish_before(in.t, end, out);
  // Online: babbling over while the run goes on -> train now and hand the models to the controller.
  if (options_.train_in_run && babbling_done() && !trained_ && pending_.empty()) {
    const learn::Dataset data = dataset();
    spdlog::info("babbling done at t = {:.2f} s with {} samples; training inside the run (the lockstep waits)",
                 cosim::to_seconds(in.t), data.n_samples());
    const TrainedModels models = train_and_write(data, [](const std::string& line) { spdlog::info("{}", line); });
    std::uint32_t version = 0;
    for (const learn::TrainedModel* m : {&models.forward1, &models.forward2, &models.inverse, &models.inverse2}) {
      cosim::ModelUpdate u;
      u.version = ++version;
      u.kind = learn::to_string(m->kind);
      const std::string bytes = learn::serialize_model(*m);
      u.model.assign(bytes.begin(), bytes.end());
      out.publish(std::move(u));
      ++counters_.model_updates_published;
    }
  }
}

learn::Dataset TrainerNode::dataset() const { return data_.finish(); }

namespace {

// Where one model's training stands, for the status line.
struct ModelProgress {
  learn::ModelKind kind;
  learn::EpochInfo epoch;
  bool done = false;
  double seconds = 0;  // [s] wall time of the whole training, once done
};

std::string status_line(const std::vector<ModelProgress>& models, int epochs, int max_fail) {
  std::string line;
  char part[128];
  for (const ModelProgress& m : models) {
    if (m.done) {
      std::snprintf(part, sizeof part, "%s done %.1f s", learn::to_string(m.kind).c_str(), m.seconds);
    } else {
      std::snprintf(part, sizeof part, "%s %d/%d mse %.2g val %d/%d", learn::to_string(m.kind).c_str(),
                    m.epoch.epoch, epochs, m.epoch.train_mse, m.epoch.validation_checks, max_fail);
    }
    line += (line.empty() ? "" : " | ") + std::string(part);
  }
  return line;
}

}  // namespace

TrainedModels TrainerNode::train_and_write(const learn::Dataset& data, const std::function<void(const std::string&)>& log,
                                           const std::function<void(const std::string&)>& status) {
  fs::create_directories(options_.out_dir);
  const std::string data_path = (fs::path(options_.out_dir) / "dataset.pb").string();
  learn::save_dataset(data, data_path);
  const std::string sha = learn::sha256_hex(learn::serialize_dataset(data));
  TrainedModels models;
  const std::array<std::pair<learn::ModelKind, learn::TrainedModel*>, 4> jobs{{
      {learn::ModelKind::forward1, &models.forward1},
      {learn::ModelKind::forward2, &models.forward2},
      {learn::ModelKind::inverse, &models.inverse},
      {learn::ModelKind::inverse2, &models.inverse2},
  }};
  // One thread per model; each LM run is independent and deterministic, so the models do not depend on the
  // scheduling. The first exception is rethrown after every thread has finished.
  std::mutex lock;
  std::exception_ptr failure;
  std::vector<std::thread> threads;
  std::vector<ModelProgress> progress;
  for (const auto& job : jobs) progress.push_back({job.first, {}});
  const learn::LmOptions lm_defaults;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    threads.emplace_back([&, i, kind = jobs[i].first, slot = jobs[i].second] {
      try {
        learn::TrainOptions o;
        o.kind = kind;
        o.hidden = learn::is_inverse(kind) ? options_.hidden_inverse : options_.hidden_forward;
        o.lm.epochs = options_.epochs;
        o.divide = options_.divide;
        o.seed = options_.seed;
        const auto t0 = std::chrono::steady_clock::now();
        *slot = learn::train_model(data, sha, o, [&](const learn::EpochInfo& e) {
          std::lock_guard<std::mutex> g(lock);
          progress[i].epoch = e;
          if (status) status(status_line(progress, options_.epochs, lm_defaults.max_fail));
        });
        const std::string path = (fs::path(options_.out_dir) / (learn::to_string(kind) + ".pb")).string();
        learn::save_model_file(*slot, path);
        std::lock_guard<std::mutex> g(lock);
        progress[i].done = true;
        progress[i].seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        counters_.train_wall_ms[learn::to_string(kind)] = std::llround(progress[i].seconds * 1e3);
        if (status) status(status_line(progress, options_.epochs, lm_defaults.max_fail));
        if (log) {
          char wall[64];
          std::snprintf(wall, sizeof wall, " (%.1f s wall)", progress[i].seconds);
          log(learn::to_string(kind) + ": " + learn::report_json(*slot) + " -> " + path + wall);
        }
      } catch (...) {
        std::lock_guard<std::mutex> g(lock);
        if (!failure) failure = std::current_exception();
      }
    });
  }
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  trained_ = true;
  return models;
}

}  // namespace softloop::control
