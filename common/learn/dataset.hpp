#pragma once
// A recorded run: tensions tau_i [N] applied over [t_i, t_{i+1}) and tip positions x_i [m] measured at
// t_i = i T (idl/learn.proto, message Dataset). Files are binary Protobuf; CSV export for plotting.

#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace softloop::learn {

struct Dataset {
  double sample_period_s = 0.0;  // T [s]
  Eigen::MatrixXd tension;       // (m x n) [N], column i = tau_i
  Eigen::MatrixXd tip_position;  // (3 x n) [m], column i = x_i, world frame
  Eigen::VectorXd tension_min;   // (m) [N]
  Eigen::VectorXd tension_max;   // (m) [N]
  std::string source;            // how it was made

  Eigen::Index n_samples() const { return tip_position.cols(); }
  Eigen::Index n_tendons() const { return tension.rows(); }
  double time(Eigen::Index i) const { return static_cast<double>(i) * sample_period_s; }  // t_i [s]
};

// Throws FileError("WHAT: FIELD = VALUE: why") unless sizes agree, n >= 2, m >= 1, T > 0, every value
// is finite, tension_min <= tension_max and every tension lies in the range the file declares,
// tension_min[j] <= tau_i[j] <= tension_max[j] (the field names the sample and the tendon).
void validate(const Dataset& data, const std::string& what);

// Binary Protobuf. load_dataset validates and, when sha256 is given, returns the hex SHA-256 of the bytes.
void save_dataset(const Dataset& data, const std::string& path);
Dataset load_dataset(const std::string& path, std::string* sha256 = nullptr);
// Same from/to bytes (`what` names the source in messages).
std::string serialize_dataset(const Dataset& data);
Dataset parse_dataset(const std::string& bytes, const std::string& what);

// Accumulates a run sample by sample (as the DDS trainer receives it): add(tau_i, x_i) for i = 0, 1, ...
class DatasetBuilder {
 public:
  // std::invalid_argument on sample_period_s <= 0 or mismatched / inverted ranges.
  DatasetBuilder(double sample_period_s, const Eigen::VectorXd& tension_min, const Eigen::VectorXd& tension_max,
                 std::string source);
  // tau_i [N] (n_tendons) applied over [t_i, t_{i+1}), x_i [m] measured at t_i; std::invalid_argument on a
  // wrong size or a non-finite value (the sample is not added).
  void add(const Eigen::Ref<const Eigen::VectorXd>& tau_i, const Eigen::Vector3d& x_i);
  long size() const { return static_cast<long>(x_.size() / 3); }
  // The dataset so far, validated (FileError "dataset being built: ..." with fewer than 2 samples).
  Dataset finish() const;

 private:
  double period_;
  Eigen::VectorXd min_, max_;
  std::string source_;
  std::vector<double> tau_, x_;
};

// CSV: header "t_s,tau_0_N,...,x_m,y_m,z_m", one row per sample.
void write_dataset_csv(const Dataset& data, std::ostream& out);

}  // namespace softloop::learn
