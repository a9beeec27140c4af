// The closed loop in one process over cosim's in-memory bus: ClockMaster integrating an analytic first-order lag
// plant (tests/unit/cosim/lag_plant.hpp: x_i -> T_i with tau = 0.1 s), a noise-free sensor, PlannerNode and
// ControllerNode with the plant's exact inverse model. With an exact inverse the arm reaches each setpoint one
// control period after it is issued, so the tracking error is bounded by one setpoint step.

#include <cmath>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "../../unit/cosim/lag_plant.hpp"
#include "control/controller_node.hpp"
#include "control/inverse_laws.hpp"
#include "cosim/clock_master.hpp"
#include "cosim/in_memory_bus.hpp"
#include "cosim/lockstep.hpp"
#include "cosim/participant.hpp"
#include "planner/planner_node.hpp"

namespace softloop {
namespace {

// Exact inverse of x_{k+1} = T + (x_k - T) a, a = exp(-h / tau):  T = (x_{k+1} - a x_k) / (1 - a)
class LagInverse : public control::InverseModel {
 public:
  explicit LagInverse(double h) : h_(h), a_(std::exp(-h / cosim::testing::LagPlant::tau)) {}
  void tensions(const Eigen::Vector3d& x_c, const Eigen::Vector3d&, const Eigen::Vector3d& x_d,
                Eigen::VectorXd& tau) const override {
    tau = (x_d - a_ * x_c) / (1 - a_);
  }
  int order() const override { return 1; }
  double sample_period_s() const override { return h_; }
  int n_tendons() const override { return 3; }

 private:
  double h_, a_;
};

struct Result {
  cosim::RunResult master, sensor, planner, controller;
  std::string tracking;
  control::Counters counters;
};

Result run(control::Mode mode, double duration_s, double controller_hz = 100.0, double latency_s = 0.0) {
  cosim::InMemoryBus bus;
  Result r;
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j)
      for (int k = 0; k <= 10; ++k) pts.emplace_back(0.5 + 0.15 * i, 0.5 + 0.15 * j, 0.5 + 0.15 * k);  // [m], T = x <= 2 N at rest
  planner::PlannerNodeOptions po;
  po.paths.paths = 1;
  po.paths.segment_s = 0.5;
  po.paths.dwell_s = 0.2;
  po.paths.max_step_m = 0.05;
  po.paths.min_segment_m = 0.5;
  std::ostringstream tracking;
  planner::PlannerNode planner_node(planner::Workspace(pts), po, &tracking);
  control::ControllerNodeOptions co;
  co.control.mode = mode;
  co.rate_hz = controller_hz;
  co.latency_ns = cosim::from_seconds(latency_s, "latency");
  control::ControllerNode controller_node(std::make_shared<control::InverseLaw>(control::LawKind::paper,
                                                                             std::make_shared<LagInverse>(0.01), 0.0),
                                          {Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(3.0)}, co);
  std::thread sensor([&] {
    cosim::ParticipantOptions o;
    o.name = "sensing";
    o.stage = 1;
    o.inputs = {cosim::DataTopic::robot_state};
    o.outputs = {cosim::DataTopic::pose_measurement};
    // one pose per 100 Hz state, declared as softloop-sensing declares (cosim/lockstep.hpp, rule 5)
    o.cadence = cosim::output_cadence(cosim::CadenceKind::every_instant, cosim::RateGrid(100), 0);
    cosim::LockstepParticipant p(bus.connect("sensing"), o);
    std::uint64_t seq = 0;
    r.sensor = p.run(
        [&](const cosim::StepInputs& in, cosim::StepOutputs& out) {
          for (const auto& st : in.robot_states) {
            cosim::PoseMeasurement m;
            m.seq = seq++;
            m.sample_time_ns = m.delivery_time_ns = st.sim_time_ns;
            m.position = st.tip_position;
            out.publish(m);
          }
        },
        nullptr);
  });
  std::thread planner([&] {
    cosim::LockstepParticipant p(bus.connect("planner"), planner::PlannerNode::participant_options("arm0"));
    r.planner = p.run([&](const cosim::StepInputs& in, cosim::StepOutputs& out) { planner_node.on_step(in, out); },
                      nullptr);
  });
  std::thread controller([&] {
    cosim::ParticipantOptions o = control::ControllerNode::participant_options("arm0");
    o.cadence = controller_node.cadence();  // as softloop-controller declares it: checked after every step
    cosim::LockstepParticipant p(bus.connect("controller"), o);
    r.controller = p.run(
        [&](const cosim::StepInputs& in, cosim::StepOutputs& out) { controller_node.on_step(in, out); }, nullptr);
  });
  {
    cosim::MasterOptions mo;
    mo.participants = {"sensing", "planner", "controller"};
    mo.duration_ns = cosim::from_seconds(duration_s, "duration");
    cosim::testing::LagPlant plant;
    cosim::ClockMaster master(bus.connect("physics"), mo);
    r.master = master.run(plant, nullptr);
  }
  sensor.join();
  planner.join();
  controller.join();
  r.tracking = tracking.str();
  r.counters = controller_node.controller().counters();
  return r;
}

// Largest |x_k - x_d,k| over tracking.csv rows.
double max_error(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  double worst = 0;
  int rows = 0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    std::string f;
    while (std::getline(ls, f, ',')) v.push_back(std::stod(f));
    worst = std::max(worst, std::sqrt(std::pow(v[4] - v[1], 2) + std::pow(v[5] - v[2], 2) + std::pow(v[6] - v[3], 2)));
    ++rows;
  }
  EXPECT_GT(rows, 100);
  return worst;
}

TEST(ClosedLoopBus, ExactInverseTracksWithinOneSetpointStep) {
  // the lag plant starts at rest at x = 0 outside the workspace; the first path starts there (p0)
  const Result r = run(control::Mode::closed, 2.5);
  ASSERT_EQ(r.master.outcome, cosim::RunOutcome::finished) << r.master.message;
  ASSERT_EQ(r.planner.outcome, cosim::RunOutcome::finished) << r.planner.message;
  ASSERT_EQ(r.controller.outcome, cosim::RunOutcome::finished) << r.controller.message;
  EXPECT_EQ(r.counters.no_measurement, 0);
  EXPECT_GT(r.counters.control, 200);
  // x(t_k) = x_d(t_{k-1}) unless a tension saturates; consecutive setpoints are <= 0.05 m apart
  EXPECT_LE(max_error(r.tracking), 0.05 + 1e-9);
}

// The real ControllerNode publishes what it declares (cosim/lockstep.hpp, rule 5: a difference fails the run) at
// control rates below, at and above 1/h and with actuation latencies of one and a half and three steps.
TEST(ClosedLoopBus, TheControllerPublishesWhatItDeclares) {
  for (const double hz : {50.0, 100.0, 300.0}) {
    for (const double latency : {0.0, 0.015, 0.03}) {
      const Result r = run(control::Mode::closed, 0.5, hz, latency);
      ASSERT_EQ(r.controller.outcome, cosim::RunOutcome::finished) << hz << " Hz, " << latency << " s: " << r.controller.message;
      ASSERT_EQ(r.master.outcome, cosim::RunOutcome::finished) << hz << " Hz, " << latency << " s: " << r.master.message;
    }
  }
}

TEST(ClosedLoopBus, OpenLoopWithAnExactModelTracksToo) {
  const Result r = run(control::Mode::open, 2.5);
  ASSERT_EQ(r.master.outcome, cosim::RunOutcome::finished) << r.master.message;
  EXPECT_LE(max_error(r.tracking), 0.05 + 1e-9);
}

}  // namespace
}  // namespace softloop
