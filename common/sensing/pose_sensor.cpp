#include "sensing/pose_sensor.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cosim/lockstep.hpp"

namespace softloop::sensing {

void validate(const SensorOptions& o) {
  const auto bad = [](const std::string& field, double value, const std::string& why) {
    std::ostringstream m;
    m << field << " = " << value << ": " << why;
    throw std::invalid_argument(m.str());
  };
  if (!std::isfinite(o.rate_hz) || o.rate_hz <= 0) bad("rate", o.rate_hz, "must be a positive rate in Hz");
  if (!std::isfinite(o.noise_sigma) || o.noise_sigma < 0) bad("noise sigma", o.noise_sigma, "must be >= 0 m");
  if (!std::isfinite(o.drop_probability) || o.drop_probability < 0 || o.drop_probability >= 1) {
    bad("drop probability", o.drop_probability, "must be in [0, 1)");
  }
  if (o.latency_ns < 0) bad("latency", cosim::to_seconds(o.latency_ns), "must be >= 0 s");
  if (o.jitter_ns < 0) bad("jitter", cosim::to_seconds(o.jitter_ns), "must be >= 0 s");
}

PoseSensor::PoseSensor(SensorOptions options)
    : options_((validate(options), options)),
      grid_(cosim::RateGrid::from_hz(options.rate_hz, "rate")),
      noise_(random::derive_seed(options.seed, 0)),
      drop_(random::derive_seed(options.seed, 1)),
      jitter_(random::derive_seed(options.seed, 2)) {}

void PoseSensor::on_state(const cosim::RobotState& state) {
  sample_until(state.sim_time_ns - 1);
  held_ = state;
}

cosim::OutputCadence PoseSensor::cadence() const {
  if (options_.drop_probability > 0.0 || options_.jitter_ns > 0) return {};
  return cosim::output_cadence(cosim::CadenceKind::every_instant, grid_, options_.latency_ns);
}

void PoseSensor::advance_to(cosim::SimTime t, std::vector<cosim::PoseMeasurement>& delivered) {
  sample_until(t);
  line_.pop_due(t, delivered);
}

void PoseSensor::sample_until(cosim::SimTime t) {
  if (!held_) {
    next_ = std::max(next_, grid_.first_at_or_after(t + 1));  // nothing to sample before the first state
    return;
  }
  for (cosim::SimTime t_n = grid_.time_of(next_); t_n <= t; t_n = grid_.time_of(++next_)) {
    ++sampled_;
    cosim::PoseMeasurement m;
    m.seq = sampled_ - 1;
    m.sample_time_ns = t_n;
    // p_n = x_tip(t_n) + sigma z
    for (int i = 0; i < 3; ++i) {
      const double z = noise_.normal();
      m.position[i] = held_->tip_position[i] + options_.noise_sigma * z;
    }
    const cosim::SimTime j =
        options_.jitter_ns > 0
            ? static_cast<cosim::SimTime>(jitter_.below_or_equal(static_cast<std::uint64_t>(options_.jitter_ns)))
            : 0;
    if (drop_.uniform() < options_.drop_probability) {
      ++dropped_;
      continue;
    }
    // d_n = max(t_n + L + j_n, d_{n-1})
    m.delivery_time_ns = std::max(t_n + options_.latency_ns + j, last_delivery_);
    last_delivery_ = m.delivery_time_ns;
    line_.push(m.delivery_time_ns, m);
  }
}

}  // namespace softloop::sensing
