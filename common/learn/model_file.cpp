#include "learn/model_file.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "app/number.hpp"
#include "app/printable.hpp"
#include "learn/file_error.hpp"

namespace softloop::learn {
namespace {

constexpr std::uint32_t k_format_version = 1;


// "a forward1 model", "an inverse model"
std::string a_model(const std::string& kind) { return (kind.rfind("inverse", 0) == 0 ? "an " : "a ") + kind + " model"; }

[[noreturn]] void fail(const std::string& what, const std::string& field, const std::string& value,
                       const std::string& why) {
  throw FileError(what + ": " + field + " = " + value + ": " + why);
}

pb::ModelKind to_pb(ModelKind k) {
  switch (k) {
    case ModelKind::forward1: return pb::FORWARD1;
    case ModelKind::forward2: return pb::FORWARD2;
    case ModelKind::inverse: return pb::INVERSE;
    case ModelKind::inverse2: return pb::INVERSE2;
  }
  return pb::MODEL_KIND_UNSPECIFIED;
}

template <class Repeated>
Eigen::VectorXd to_vector(const std::string& what, const std::string& field, const Repeated& r, long expected) {
  if (r.size() != expected)
    fail(what, field, std::to_string(r.size()) + " values", "expected " + std::to_string(expected));
  Eigen::VectorXd v(expected);
  for (long i = 0; i < expected; ++i) {
    if (!std::isfinite(r.Get(static_cast<int>(i))))
      fail(what, field + "[" + std::to_string(i) + "]", app::number(r.Get(static_cast<int>(i))), "not finite");
    v[i] = r.Get(static_cast<int>(i));
  }
  return v;
}

void to_pb(const MinMaxScaling& s, pb::Scaling* p) {
  p->mutable_x_min()->Add(s.x_min.data(), s.x_min.data() + s.x_min.size());
  p->mutable_x_max()->Add(s.x_max.data(), s.x_max.data() + s.x_max.size());
  p->set_y_min(s.y_min);
  p->set_y_max(s.y_max);
}

MinMaxScaling from_pb(const std::string& what, const std::string& field, const pb::Scaling& p, long rows) {
  MinMaxScaling s;
  s.x_min = to_vector(what, field + ".x_min", p.x_min(), rows);
  s.x_max = to_vector(what, field + ".x_max", p.x_max(), rows);
  s.y_min = p.y_min();
  s.y_max = p.y_max();
  if (!std::isfinite(s.y_min) || !std::isfinite(s.y_max) || !(s.y_max > s.y_min))
    fail(what, field + ".y_min/y_max", app::number(s.y_min) + "/" + app::number(s.y_max), "need finite y_min < y_max");
  for (long r = 0; r < rows; ++r)
    if (s.x_min[r] > s.x_max[r])
      fail(what, field + ".x_min[" + std::to_string(r) + "]", app::number(s.x_min[r]), "exceeds x_max " + app::number(s.x_max[r]));
  return s;
}

void check_names(const std::string& what, const std::string& field,
                 const google::protobuf::RepeatedPtrField<std::string>& got, const std::vector<std::string>& want,
                 const std::string& kind) {
  if (static_cast<std::size_t>(got.size()) != want.size())
    fail(what, field, std::to_string(got.size()) + " names",
         a_model(kind) + " has " + std::to_string(want.size()));
  for (std::size_t i = 0; i < want.size(); ++i)
    if (got.Get(static_cast<int>(i)) != want[i])
      fail(what, field + "[" + std::to_string(i) + "]", "'" + app::printable(got.Get(static_cast<int>(i))) + "'",
           a_model(kind) + " has '" + want[i] + "' there");
}

// The training report's numbers lie in the ranges the format declares (idl/learn.proto): errors and gradients
// >= 0 (NaN: an empty subset, or the record before the first epoch), mu and seconds finite and >= 0,
// best_epoch <= epochs, at most one history record per epoch.
void check_report(const std::string& what, const pb::TrainingReport& r) {
  const auto non_negative = [&](const std::string& field, double v) {
    if (!(std::isfinite(v) && v >= 0.0)) fail(what, field, app::number(v), "must be finite and >= 0");
  };
  const auto error = [&](const std::string& field, double v) {
    if (!std::isnan(v) && !(std::isfinite(v) && v >= 0.0))
      fail(what, field, app::number(v), "must be finite and >= 0 (or NaN: an empty subset)");
  };
  error("report.train_mse", r.train_mse());
  error("report.validation_mse", r.validation_mse());
  error("report.test_mse", r.test_mse());
  error("report.train_rmse", r.train_rmse());
  error("report.validation_rmse", r.validation_rmse());
  error("report.test_rmse", r.test_rmse());
  non_negative("report.seconds", r.seconds());
  non_negative("report.mu_final", r.mu_final());
  if (r.best_epoch() > r.epochs())
    fail(what, "report.best_epoch", std::to_string(r.best_epoch()), "exceeds report.epochs = " + std::to_string(r.epochs()));
  if (static_cast<std::uint64_t>(r.history_size()) > static_cast<std::uint64_t>(r.epochs()) + 1)
    fail(what, "report.history", std::to_string(r.history_size()) + " records",
         "more than report.epochs + 1 = " + std::to_string(static_cast<std::uint64_t>(r.epochs()) + 1));
  for (int i = 0; i < r.history_size(); ++i) {
    const pb::EpochRecord& e = r.history(i);
    const std::string at = "report.history[" + std::to_string(i) + "]";
    if (e.epoch() > r.epochs())
      fail(what, at + ".epoch", std::to_string(e.epoch()), "exceeds report.epochs = " + std::to_string(r.epochs()));
    non_negative(at + ".mu", e.mu());
    error(at + ".train_mse", e.train_mse());
    error(at + ".validation_mse", e.validation_mse());
    error(at + ".test_mse", e.test_mse());
    error(at + ".gradient", e.gradient());
  }
}

}  // namespace

std::string serialize_model(const TrainedModel& m) {
  pb::ModelFile f;
  f.set_format_version(k_format_version);
  f.set_kind(to_pb(m.kind));
  f.set_sample_period_s(m.sample_period_s);
  auto* layout = f.mutable_layout();
  layout->set_n_tendons(static_cast<std::uint32_t>(m.n_tendons));
  for (const auto& n : input_names(m.kind, m.n_tendons)) layout->add_inputs(n);
  for (const auto& n : output_names(m.kind, m.n_tendons)) layout->add_outputs(n);
  to_pb(m.input_scaling, f.mutable_input_scaling());
  to_pb(m.output_scaling, f.mutable_output_scaling());
  auto* net = f.mutable_network();
  net->set_n_inputs(static_cast<std::uint32_t>(m.net.n_inputs()));
  net->set_n_hidden(static_cast<std::uint32_t>(m.net.n_hidden()));
  net->set_n_outputs(static_cast<std::uint32_t>(m.net.n_outputs()));
  net->mutable_w1()->Add(m.net.W1.data(), m.net.W1.data() + m.net.W1.size());
  net->mutable_b1()->Add(m.net.b1.data(), m.net.b1.data() + m.net.b1.size());
  net->mutable_w2()->Add(m.net.W2.data(), m.net.W2.data() + m.net.W2.size());
  net->mutable_b2()->Add(m.net.b2.data(), m.net.b2.data() + m.net.b2.size());
  f.set_dataset_sha256(m.dataset_sha256);
  f.set_dataset_source(m.dataset_source);
  *f.mutable_report() = m.report;
  return f.SerializeAsString();
}

TrainedModel parse_model(const std::string& bytes, const std::string& what, std::optional<ModelKind> expected) {
  pb::ModelFile f;
  if (bytes.empty()) fail(what, "file", "empty", "not a softloop model file");
  if (!f.ParseFromString(bytes))
    fail(what, "file", std::to_string(bytes.size()) + " bytes", "not a softloop model file (corrupt or truncated Protobuf)");
  if (f.format_version() != k_format_version)
    fail(what, "format_version", std::to_string(f.format_version()),
         "expected " + std::to_string(k_format_version) + " (not a model file, or another version)");
  TrainedModel m;
  switch (f.kind()) {
    case pb::FORWARD1: m.kind = ModelKind::forward1; break;
    case pb::FORWARD2: m.kind = ModelKind::forward2; break;
    case pb::INVERSE: m.kind = ModelKind::inverse; break;
    case pb::INVERSE2: m.kind = ModelKind::inverse2; break;
    default:
      fail(what, "kind", std::to_string(static_cast<int>(f.kind())), "expected FORWARD1, FORWARD2, INVERSE or INVERSE2");
  }
  const std::string kind = to_string(m.kind);
  if (expected && *expected != m.kind)
    fail(what, "kind", kind, "expected " + a_model(to_string(*expected)));
  m.sample_period_s = f.sample_period_s();
  if (!std::isfinite(m.sample_period_s) || !(m.sample_period_s > 0.0))
    fail(what, "sample_period_s", app::number(m.sample_period_s), "must be finite and > 0");
  if (!f.has_layout()) fail(what, "layout", "missing", "a model file needs its layout");
  m.n_tendons = f.layout().n_tendons();
  if (m.n_tendons < 1 || m.n_tendons > 1000) fail(what, "layout.n_tendons", std::to_string(m.n_tendons), "must be in [1, 1000]");
  const auto inputs = input_names(m.kind, m.n_tendons), outputs = output_names(m.kind, m.n_tendons);
  check_names(what, "layout.inputs", f.layout().inputs(), inputs, kind);
  check_names(what, "layout.outputs", f.layout().outputs(), outputs, kind);
  const long I = static_cast<long>(inputs.size()), K = static_cast<long>(outputs.size());
  const auto& n = f.network();
  if (n.n_inputs() != I) fail(what, "network.n_inputs", std::to_string(n.n_inputs()), "layout has " + std::to_string(I) + " inputs");
  if (n.n_outputs() != K) fail(what, "network.n_outputs", std::to_string(n.n_outputs()), "layout has " + std::to_string(K) + " outputs");
  const long H = n.n_hidden();
  if (H < 1 || H > 100000) fail(what, "network.n_hidden", std::to_string(H), "must be in [1, 100000]");
  m.net = Mlp(I, H, K);
  m.net.W1.reshaped() = to_vector(what, "network.w1", n.w1(), H * I);
  m.net.b1 = to_vector(what, "network.b1", n.b1(), H);
  m.net.W2.reshaped() = to_vector(what, "network.w2", n.w2(), K * H);
  m.net.b2 = to_vector(what, "network.b2", n.b2(), K);
  m.input_scaling = from_pb(what, "input_scaling", f.input_scaling(), I);
  m.output_scaling = from_pb(what, "output_scaling", f.output_scaling(), K);
  m.dataset_sha256 = f.dataset_sha256();
  if (m.dataset_sha256.size() != 64 || m.dataset_sha256.find_first_not_of("0123456789abcdef") != std::string::npos)
    fail(what, "dataset_sha256", "'" + app::printable(m.dataset_sha256) + "'", "expected 64 lower-case hex digits");
  m.dataset_source = f.dataset_source();
  check_report(what, f.report());
  m.report = f.report();
  return m;
}

void save_model_file(const TrainedModel& model, const std::string& path) { write_file_bytes(path, serialize_model(model)); }

TrainedModel load_model_file(const std::string& path, std::optional<ModelKind> expected) {
  return parse_model(read_file_bytes(path), path, expected);
}

void check_sample_period(const TrainedModel& model, double period_s, const std::string& what, double rel_tol) {
  if (!(std::abs(period_s - model.sample_period_s) <= rel_tol * model.sample_period_s))
    throw FileError(what + ": sample_period_s = " + app::number(model.sample_period_s) + ": the " + to_string(model.kind) +
                    " model was trained at this period and cannot be used at period " + app::number(period_s) + " s");
}

}  // namespace softloop::learn
