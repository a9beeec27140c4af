// TrainerNode in one process over cosim's in-memory bus: ClockMaster integrating the analytic lag plant
// (tests/unit/cosim/lag_plant.hpp: x_{i+1} = T_i + (x_i - T_i) a, a = exp(-h / tau)), a noise-free sensor and the
// trainer babbling at 100 Hz. The recorded dataset must follow the sample convention exactly (tau_i held over
// [t_i, t_{i+1}), x_i the tip at t_i): every sample pair satisfies the plant's exact recursion. Then the four models
// are trained on it and written, each loadable with its kind and the sample period.

#include <cmath>
#include <filesystem>
#include <thread>

#include <unistd.h>

#include <gtest/gtest.h>

#include "../../unit/cosim/lag_plant.hpp"
#include "control/trainer_node.hpp"
#include "cosim/clock_master.hpp"
#include "cosim/in_memory_bus.hpp"
#include "cosim/participant.hpp"
#include "learn/model_file.hpp"

namespace softloop {
namespace {

// One babbling run over the bus: ClockMaster with macro step h, the sensor, the trainer. Fails the test on a
// run that does not finish.
void babble(control::TrainerNode& trainer, cosim::SimTime step_ns, double duration_s, double state_rate_hz = 100.0) {
  cosim::InMemoryBus bus;
  cosim::RunResult sensor_result, trainer_result, master_result;
  std::thread sensor([&] {
    cosim::ParticipantOptions o;
    o.name = "sensing";
    o.stage = 1;
    o.inputs = {cosim::DataTopic::robot_state};
    o.outputs = {cosim::DataTopic::pose_measurement};
    cosim::LockstepParticipant p(bus.connect("sensing"), o);
    std::uint64_t seq = 0;
    sensor_result = p.run(
        [&](const cosim::StepInputs& in, cosim::StepOutputs& outputs) {
          for (const auto& st : in.robot_states) {
            cosim::PoseMeasurement m;
            m.seq = seq++;
            m.sample_time_ns = m.delivery_time_ns = st.sim_time_ns;
            m.position = st.tip_position;
            outputs.publish(m);
          }
        },
        nullptr);
  });
  std::thread babbler([&] {
    cosim::LockstepParticipant p(bus.connect("trainer"), control::TrainerNode::participant_options("arm0"));
    trainer_result = p.run([&](const cosim::StepInputs& in, cosim::StepOutputs& o) { trainer.on_step(in, o); }, nullptr);
  });
  {
    cosim::MasterOptions mo;
    mo.participants = {"sensing", "trainer"};
    mo.step_ns = step_ns;
    mo.state_rate_hz = state_rate_hz;
    mo.duration_ns = cosim::from_seconds(duration_s, "duration");
    cosim::testing::LagPlant plant;
    cosim::ClockMaster master(bus.connect("physics"), mo);
    master_result = master.run(plant, nullptr);
  }
  sensor.join();
  babbler.join();
  ASSERT_EQ(master_result.outcome, cosim::RunOutcome::finished) << master_result.message;
  ASSERT_EQ(sensor_result.outcome, cosim::RunOutcome::finished) << sensor_result.message;
  ASSERT_EQ(trainer_result.outcome, cosim::RunOutcome::finished) << trainer_result.message;
}

TEST(TrainerBus, BabblingRecordsTheSampleConventionAndTrainsFourModels) {
  const std::filesystem::path out = std::filesystem::temp_directory_path() / ("softloop-trainer-bus-" + std::to_string(getpid()));
  std::filesystem::remove_all(out);
  control::TrainerNodeOptions to;
  to.babble_duration_s = 3.0;
  to.epochs = 2;
  to.hidden_forward = 4;
  to.hidden_inverse = 4;
  to.out_dir = out.string();
  control::TrainerNode trainer({Eigen::VectorXd::Zero(3), Eigen::VectorXd::Constant(3, 3.0)}, to);
  babble(trainer, 10'000'000, 3.0);
  if (HasFatalFailure()) return;
  EXPECT_TRUE(trainer.babbling_done());
  EXPECT_EQ(trainer.counters().commands_published, 300);
  EXPECT_EQ(trainer.counters().samples_recorded, 300);
  EXPECT_EQ(trainer.counters().samples_skipped, 0);
  EXPECT_EQ(trainer.counters().stale_samples, 0);

  const learn::Dataset d = trainer.dataset();
  ASSERT_EQ(d.n_samples(), 300);
  EXPECT_DOUBLE_EQ(d.sample_period_s, 0.01);
  const double a = std::exp(-0.01 / cosim::testing::LagPlant::tau);
  double worst = 0, moved = 0;
  for (Eigen::Index i = 0; i + 1 < d.n_samples(); ++i) {
    EXPECT_TRUE((d.tension.col(i).array() >= 0.0).all() && (d.tension.col(i).array() <= 3.0).all()) << i;
    // x_{i+1} = T_i + (x_i - T_i) a: tau_i acted over exactly [t_i, t_{i+1}]
    const Eigen::Vector3d next = d.tension.col(i) + (d.tip_position.col(i) - d.tension.col(i)) * a;
    worst = std::max(worst, (next - d.tip_position.col(i + 1)).cwiseAbs().maxCoeff());
    moved = std::max(moved, (d.tension.col(i + 1) - d.tension.col(0)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-12) << "a sample pair breaks the plant's recursion: tau_i is not the tension over [t_i, t_{i+1})";
  EXPECT_GT(moved, 0.5) << "the babbling moves the tensions";

  const control::TrainedModels m = trainer.train_and_write(d);
  for (const auto& [kind, name] : {std::pair{learn::ModelKind::forward1, "forward1"}, {learn::ModelKind::forward2, "forward2"},
                                   {learn::ModelKind::inverse, "inverse"}, {learn::ModelKind::inverse2, "inverse2"}}) {
    const std::string path = (out / (std::string(name) + ".pb")).string();
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    const learn::TrainedModel loaded = learn::load_model_file(path, kind);
    EXPECT_DOUBLE_EQ(loaded.sample_period_s, 0.01) << name;
  }
  EXPECT_TRUE(std::filesystem::exists(out / "dataset.pb"));
  EXPECT_EQ(m.forward2.kind, learn::ModelKind::forward2);
  EXPECT_EQ(trainer.counters().train_wall_ms.size(), 4u);
  std::filesystem::remove_all(out);
}

// A TRAIN phase's longer macro step (time.train_step_s): with h = 100 ms = 10 T the trainer publishes each
// step's ten commands ahead, stamped with their instants (and a 20 ms actuation latency), and the physics applies
// each at its instant inside the step: the dataset is the one of h = T = 10 ms, bit for bit, in a tenth of the
// barriers. The run lasts until the step after the one that records the last instant (2.99 s): 3.1 s. With
// states at 50 Hz a command instant falls between two states, where the physics splits its integration.
TEST(TrainerBus, ALongerStepRecordsTheSameDatasetBitForBit) {
  control::TrainerNodeOptions to;
  to.babble_duration_s = 3.0;
  to.latency_ns = 20'000'000;
  for (const double state_rate_hz : {100.0, 50.0}) {
    control::TrainerNode fine({Eigen::VectorXd::Zero(3), Eigen::VectorXd::Constant(3, 3.0)}, to);
    control::TrainerNode coarse({Eigen::VectorXd::Zero(3), Eigen::VectorXd::Constant(3, 3.0)}, to);
    babble(fine, 10'000'000, 3.0, state_rate_hz);
    babble(coarse, 100'000'000, 3.1, state_rate_hz);
    if (HasFatalFailure()) return;
    EXPECT_TRUE(coarse.babbling_done());
    EXPECT_EQ(coarse.counters().samples_recorded, fine.counters().samples_recorded);
    EXPECT_EQ(coarse.counters().samples_skipped, fine.counters().samples_skipped);
    EXPECT_EQ(coarse.counters().stale_samples, fine.counters().stale_samples);
    EXPECT_EQ(coarse.counters().commands_published, 300);
    const learn::Dataset a = fine.dataset(), b = coarse.dataset();
    ASSERT_EQ(a.n_samples(), b.n_samples());
    EXPECT_TRUE(a.tension == b.tension) << "the babbling tensions differ";
    EXPECT_TRUE(a.tip_position == b.tip_position)
        << state_rate_hz << " Hz states: max difference " << (a.tip_position - b.tip_position).cwiseAbs().maxCoeff() << " m";
  }
}

}  // namespace
}  // namespace softloop
