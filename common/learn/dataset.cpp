#include "learn/dataset.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <proto/learn.pb.h>

#include "app/number.hpp"
#include "learn/file_error.hpp"
#include "learn/sha256.hpp"

namespace softloop::learn {
namespace {

constexpr std::uint32_t k_format_version = 1;


[[noreturn]] void fail(const std::string& what, const std::string& field, const std::string& value,
                       const std::string& why) {
  throw FileError(what + ": " + field + " = " + value + ": " + why);
}

void check_finite(const std::string& what, const std::string& field, const Eigen::MatrixXd& M) {
  for (Eigen::Index c = 0; c < M.cols(); ++c)
    for (Eigen::Index r = 0; r < M.rows(); ++r)
      if (!std::isfinite(M(r, c)))
        fail(what, field + "[" + std::to_string(c * M.rows() + r) + "]", app::number(M(r, c)), "not finite");
}

}  // namespace

void validate(const Dataset& d, const std::string& what) {
  if (!(d.sample_period_s > 0.0) || !std::isfinite(d.sample_period_s))
    fail(what, "sample_period_s", app::number(d.sample_period_s), "must be finite and > 0");
  if (d.n_tendons() < 1) fail(what, "n_tendons", std::to_string(d.n_tendons()), "must be >= 1");
  if (d.tip_position.rows() != 3)
    fail(what, "tip_position", std::to_string(d.tip_position.rows()) + " rows", "must have 3 (x, y, z)");
  if (d.n_samples() < 2) fail(what, "n_samples", std::to_string(d.n_samples()), "must be >= 2");
  if (d.tension.cols() != d.n_samples())
    fail(what, "tension", std::to_string(d.tension.cols()) + " samples",
         "tip_position has " + std::to_string(d.n_samples()));
  if (d.tension_min.size() != d.n_tendons() || d.tension_max.size() != d.n_tendons())
    fail(what, "tension_min/tension_max", std::to_string(d.tension_min.size()) + "/" + std::to_string(d.tension_max.size()) + " entries",
         "must have n_tendons = " + std::to_string(d.n_tendons()));
  check_finite(what, "tension", d.tension);
  check_finite(what, "tip_position", d.tip_position);
  check_finite(what, "tension_min", d.tension_min);
  check_finite(what, "tension_max", d.tension_max);
  for (Eigen::Index j = 0; j < d.n_tendons(); ++j)
    if (d.tension_min[j] > d.tension_max[j])
      fail(what, "tension_min[" + std::to_string(j) + "]", app::number(d.tension_min[j]),
           "exceeds tension_max " + app::number(d.tension_max[j]));
  // every tau_i inside the range the file declares: tension_min[j] <= tau_i[j] <= tension_max[j]
  for (Eigen::Index i = 0; i < d.n_samples(); ++i)
    for (Eigen::Index j = 0; j < d.n_tendons(); ++j)
      if (!(d.tension(j, i) >= d.tension_min[j] && d.tension(j, i) <= d.tension_max[j]))
        fail(what, "tension[" + std::to_string(i * d.n_tendons() + j) + "] (sample " + std::to_string(i) + ", tendon " +
                       std::to_string(j) + ")",
             app::number(d.tension(j, i)),
             "outside the declared range [tension_min[" + std::to_string(j) + "], tension_max[" + std::to_string(j) +
                 "]] = [" + app::number(d.tension_min[j]) + ", " + app::number(d.tension_max[j]) + "] N");
}

std::string serialize_dataset(const Dataset& d) {
  validate(d, "dataset to write");
  pb::Dataset m;
  m.set_format_version(k_format_version);
  m.set_sample_period_s(d.sample_period_s);
  m.set_n_tendons(static_cast<std::uint32_t>(d.n_tendons()));
  m.set_n_samples(static_cast<std::uint32_t>(d.n_samples()));
  m.mutable_tension()->Add(d.tension.data(), d.tension.data() + d.tension.size());
  m.mutable_tip_position()->Add(d.tip_position.data(), d.tip_position.data() + d.tip_position.size());
  m.mutable_tension_min()->Add(d.tension_min.data(), d.tension_min.data() + d.tension_min.size());
  m.mutable_tension_max()->Add(d.tension_max.data(), d.tension_max.data() + d.tension_max.size());
  m.set_source(d.source);
  return m.SerializeAsString();
}

Dataset parse_dataset(const std::string& bytes, const std::string& what) {
  pb::Dataset m;
  if (bytes.empty()) fail(what, "file", "empty", "not a softloop dataset");
  if (!m.ParseFromString(bytes)) fail(what, "file", std::to_string(bytes.size()) + " bytes", "not a softloop dataset (corrupt or truncated Protobuf)");
  if (m.format_version() != k_format_version)
    fail(what, "format_version", std::to_string(m.format_version()), "expected " + std::to_string(k_format_version) + " (not a dataset, or another version)");
  const long n = m.n_samples(), nt = m.n_tendons();
  if (nt < 1) fail(what, "n_tendons", std::to_string(nt), "must be >= 1");
  if (n < 2) fail(what, "n_samples", std::to_string(n), "must be >= 2");
  // tip_position first: it bounds n (a repeated field holds < 2^31 values), so that n x n_tendons (< 2^32) cannot
  // overflow
  if (m.tip_position_size() != n * 3)
    fail(what, "tip_position", std::to_string(m.tip_position_size()) + " values", "expected n_samples x 3 = " + std::to_string(n * 3) + " (truncated?)");
  if (m.tension_size() != n * nt)
    fail(what, "tension", std::to_string(m.tension_size()) + " values", "expected n_samples x n_tendons = " + std::to_string(n * nt) + " (truncated?)");
  if (m.tension_min_size() != nt || m.tension_max_size() != nt)
    fail(what, "tension_min/tension_max", std::to_string(m.tension_min_size()) + "/" + std::to_string(m.tension_max_size()) + " values",
         "expected n_tendons = " + std::to_string(nt));
  Dataset d;
  d.sample_period_s = m.sample_period_s();
  d.tension = Eigen::Map<const Eigen::MatrixXd>(m.tension().data(), nt, n);
  d.tip_position = Eigen::Map<const Eigen::MatrixXd>(m.tip_position().data(), 3, n);
  d.tension_min = Eigen::Map<const Eigen::VectorXd>(m.tension_min().data(), nt);
  d.tension_max = Eigen::Map<const Eigen::VectorXd>(m.tension_max().data(), nt);
  d.source = m.source();
  validate(d, what);
  return d;
}

void save_dataset(const Dataset& d, const std::string& path) { write_file_bytes(path, serialize_dataset(d)); }

Dataset load_dataset(const std::string& path, std::string* sha256) {
  const std::string bytes = read_file_bytes(path);
  Dataset d = parse_dataset(bytes, path);
  if (sha256) *sha256 = sha256_hex(bytes);
  return d;
}

DatasetBuilder::DatasetBuilder(double sample_period_s, const Eigen::VectorXd& tension_min,
                               const Eigen::VectorXd& tension_max, std::string source)
    : period_(sample_period_s), min_(tension_min), max_(tension_max), source_(std::move(source)) {
  if (!(period_ > 0.0) || !std::isfinite(period_))
    throw std::invalid_argument("dataset builder: sample_period_s = " + app::number(period_) + ": must be finite and > 0");
  if (min_.size() < 1 || min_.size() != max_.size() || !(min_.array() <= max_.array()).all())
    throw std::invalid_argument("dataset builder: tension ranges must be non-empty, of equal size, min <= max");
}

void DatasetBuilder::add(const Eigen::Ref<const Eigen::VectorXd>& tau_i, const Eigen::Vector3d& x_i) {
  if (tau_i.size() != min_.size())
    throw std::invalid_argument("dataset builder: sample " + std::to_string(size()) + " has " +
                                std::to_string(tau_i.size()) + " tensions, expected " + std::to_string(min_.size()));
  if (!tau_i.allFinite() || !x_i.allFinite())
    throw std::invalid_argument("dataset builder: sample " + std::to_string(size()) + " has a non-finite value");
  tau_.insert(tau_.end(), tau_i.data(), tau_i.data() + tau_i.size());
  x_.insert(x_.end(), x_i.data(), x_i.data() + 3);
}

Dataset DatasetBuilder::finish() const {
  Dataset d;
  d.sample_period_s = period_;
  d.tension = Eigen::Map<const Eigen::MatrixXd>(tau_.data(), min_.size(), size());
  d.tip_position = Eigen::Map<const Eigen::MatrixXd>(x_.data(), 3, size());
  d.tension_min = min_;
  d.tension_max = max_;
  d.source = source_;
  validate(d, "dataset being built");
  return d;
}

void write_dataset_csv(const Dataset& d, std::ostream& out) {
  out << "t_s";
  for (Eigen::Index j = 0; j < d.n_tendons(); ++j) out << ",tau_" << j << "_N";
  out << ",x_m,y_m,z_m\n";
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  for (Eigen::Index i = 0; i < d.n_samples(); ++i) {
    out << d.time(i);
    for (Eigen::Index j = 0; j < d.n_tendons(); ++j) out << ',' << d.tension(j, i);
    for (int c = 0; c < 3; ++c) out << ',' << d.tip_position(c, i);
    out << '\n';
  }
}

}  // namespace softloop::learn
