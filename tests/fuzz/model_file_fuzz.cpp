// Model files (binary Protobuf, idl/learn.proto ModelFile), as loaded from disk or received as a ModelUpdate
// payload: learn::parse_model either returns a model whose network and scalings fit together, which then predicts
// (with its Jacobian) and becomes the law that needs it, or refuses with a FileError naming the file.

#include <cstdint>
#include <cstdlib>

#include <Eigen/Core>

#include "control/learned_models.hpp"
#include "fuzz_support.hpp"
#include "learn/file_error.hpp"
#include "learn/model_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace softloop;
  const std::string bytes = fuzz::text(data, size);
  try {
    const learn::TrainedModel m = learn::parse_model(bytes, "model.pb");
    const Eigen::Index n_in = m.net.n_inputs(), n_out = m.net.n_outputs();
    if (m.input_scaling.x_min.size() != n_in || m.output_scaling.x_min.size() != n_out) std::abort();
    learn::PredictWork work(m);
    const Eigen::VectorXd u = m.input_scaling.x_min;
    Eigen::VectorXd y(n_out);
    Eigen::MatrixXd dy_du(n_out, n_in);
    learn::predict_one(m, u, y, dy_du, work);
    for (const auto kind : {control::LawKind::paper, control::LawKind::inverse2, control::LawKind::mpc}) {
      control::LawOptions o;
      o.kind = kind;
      if (control::required_model(kind) != learn::to_string(m.kind)) continue;
      (void)control::parse_law(o, bytes, "model.pb");
    }
  } catch (const learn::FileError& e) {
    fuzz::expect_names(e.what(), "model.pb");
  }
  return 0;
}
