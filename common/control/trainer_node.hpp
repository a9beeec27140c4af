#pragma once
// The trainer as a co-simulation participant (stage 2, like the controller): motor babbling over DDS.
//
// At every trainer instant t_i = i T (T = 1 / rate) during the babbling run it publishes the babbling tensions
// tau_i = B(t_i) (learn::BabblingSignal, seeded, inside each tendon's range), delayed by the actuation latency
// like a controller's command, and records the sample (x_i, tau_i) with x_i the newest PoseMeasurement
// delivered at <= t_i, so sensor noise, drops, rate and latency shape the data exactly as they shape what a
// controller sees. Samples before the first measurement arrives are skipped (counted). With a macro step h
// longer than T (a TRAIN phase's time.train_step_s) each step publishes the commands due inside it ahead, stamped
// with their instants, and records the instants up to t_k: the same samples as with h = T.
//
// Then it trains four models on the recorded Dataset, the paper's three (first-order NARX, second-order NARX,
// inverse) and the second-order inverse, one thread each, writes dataset.pb, forward1.pb, forward2.pb,
// inverse.pb, inverse2.pb into the output folder, and publishes each model as a ModelUpdate (kind, version 1-4). With train_in_run (an online scenario: babbling shorter than
// the run, a controller waiting for its model) this happens inside the run at the first step after babbling
// ends; the lockstep waits while it trains, so the step timeouts must cover it. Otherwise (the usual TRAIN
// phase, whose run ends with the babbling) the service calls train_and_write() after the run and the model
// files are the result.

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "control/tendon_range.hpp"
#include "control/command_delay.hpp"
#include "cosim/participant.hpp"
#include "cosim/time.hpp"
#include "learn/babbling.hpp"
#include "learn/dataset.hpp"
#include "learn/divide.hpp"
#include "learn/trained_model.hpp"

namespace softloop::control {

struct TrainerNodeOptions {
  double rate_hz = 100.0;              // [Hz] sample rate = 1 / the models' sample period
  cosim::SimTime latency_ns = 0;       // [ns] actuation latency of the babbling commands
  double babble_duration_s = 70.0;     // [s] samples n = round(duration * rate)
  learn::BabblingOptions babbling;
  std::uint64_t seed = 1;              // babbling signal and training seeds
  int epochs = 100;                    // LM epoch cap
  long hidden_forward = 40;
  long hidden_inverse = 30;            // both inverse models
  learn::Divide divide = learn::Divide::random;
  std::string out_dir;                 // dataset and model files
  bool train_in_run = false;           // train (and publish ModelUpdates) inside the run once babbling ends
};

struct TrainerCounters {
  std::int64_t commands_published = 0;
  std::int64_t samples_recorded = 0;
  std::int64_t samples_skipped = 0;    // no measurement delivered yet
  std::int64_t stale_samples = 0;      // x_i repeated: no new measurement since the previous sample
  std::int64_t model_updates_published = 0;
  std::map<std::string, std::int64_t> train_wall_ms;  // [ms] wall time of each model's training, by kind
};

struct TrainedModels {
  learn::TrainedModel forward1, forward2, inverse, inverse2;
};

class TrainerNode {
 public:
  TrainerNode(TendonRange range, TrainerNodeOptions options);

  void on_step(const cosim::StepInputs& in, cosim::StepOutputs& out);

  bool babbling_done() const { return next_record_ >= n_samples_; }
  bool trained() const { return trained_; }
  // The recorded samples so far as a Dataset (throws learn::FileError if fewer than 2).
  learn::Dataset dataset() const;

  // Trains the four models on `data` in parallel (one thread each), writes the files into options.out_dir;
  // returns the models. `log` receives one line per model as it finishes (its report and wall time); `status`
  // receives, after every epoch of any model, one line on all four, e.g.
  //   "forward1 12/100 mse 3.1e-05 val 0/6 | forward2 done 21.4 s | inverse 40/100 ... | inverse2 ..."
  // Both are called from one thread at a time.
  TrainedModels train_and_write(const learn::Dataset& data, const std::function<void(const std::string&)>& log = {},
                                const std::function<void(const std::string&)>& status = {});

  const TrainerCounters& counters() const { return counters_; }
  static cosim::ParticipantOptions participant_options(const std::string& robot_id);

 private:
  void babbling_tension(cosim::SimTime t_i);

  TendonRange range_;
  TrainerNodeOptions options_;
  learn::BabblingSignal signal_;
  cosim::RateGrid grid_;
  std::int64_t n_samples_;
  std::int64_t next_record_ = 0;     // the next instant to record
  std::int64_t next_command_ = 0;    // the next instant whose command is to be published
  struct Delivered {
    cosim::SimTime delivery_time_ns;  // [ns]
    std::array<double, 3> position;   // [m]
  };
  std::deque<Delivered> poses_;      // delivered, not yet the newest at a recorded instant
  std::optional<std::array<double, 3>> x_latest_;
  bool x_used_ = false;
  learn::DatasetBuilder data_;       // the recorded samples (tau_i, x_i)
  Eigen::VectorXd tau_scratch_;
  CommandDelay pending_;
  bool trained_ = false;
  TrainerCounters counters_;
};

}  // namespace softloop::control
