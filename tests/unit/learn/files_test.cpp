// Dataset and model files: round trips, and corrupt, truncated and mismatched files refused with clear
// messages naming the file and the field.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "app/number.hpp"
#include "learn/dataset.hpp"
#include "learn/file_error.hpp"
#include "learn/inverse_model.hpp"
#include "learn/model_file.hpp"
#include "learn/training.hpp"

namespace softloop::learn {
namespace {

namespace fs = std::filesystem;

class Files : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("learn_files_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  static Dataset small_dataset() {
    Dataset d;
    d.sample_period_s = 0.01;
    const long n = 60;
    d.tension.resize(3, n);
    d.tip_position.resize(3, n);
    for (long i = 0; i < n; ++i) {
      d.tension.col(i) << 1.0 + std::sin(0.1 * i), 1.0 + std::cos(0.13 * i), 0.5;
      d.tip_position.col(i) << 0.1 + 0.01 * std::sin(0.1 * i), 0.01 * std::cos(0.07 * i), -0.02 + 1e-3 * i / n;
    }
    d.tension_min = Eigen::VectorXd::Zero(3);
    d.tension_max = Eigen::VectorXd::Constant(3, 2.0);
    d.source = "unit test";
    return d;
  }
  static TrainedModel small_model(ModelKind kind) {
    TrainOptions o;
    o.kind = kind;
    o.hidden = 3;
    o.lm.epochs = 3;
    return train_model(small_dataset(), std::string(64, 'a'), o);
  }
  static void write(const std::string& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

  template <class F>
  static std::string error_of(F&& f) {
    try {
      f();
    } catch (const FileError& e) {
      return e.what();
    }
    return "(no error)";
  }

  fs::path dir_;
};

TEST_F(Files, DatasetRoundTripAndHash) {
  const Dataset d = small_dataset();
  save_dataset(d, path("d.pb"));
  std::string hash;
  const Dataset back = load_dataset(path("d.pb"), &hash);
  EXPECT_EQ(back.tension, d.tension);
  EXPECT_EQ(back.tip_position, d.tip_position);
  EXPECT_EQ(back.sample_period_s, d.sample_period_s);
  EXPECT_EQ(back.source, d.source);
  EXPECT_EQ(hash.size(), 64u);
  std::ostringstream csv;
  write_dataset_csv(d, csv);
  const std::string text = csv.str();
  EXPECT_EQ(text.substr(0, text.find('\n')), "t_s,tau_0_N,tau_1_N,tau_2_N,x_m,y_m,z_m");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 61);
}

TEST_F(Files, BadDatasetsAreRefused) {
  EXPECT_NE(error_of([&] { load_dataset(path("missing.pb")); }).find("missing.pb: cannot open"), std::string::npos);
  write(path("empty.pb"), "");
  EXPECT_NE(error_of([&] { load_dataset(path("empty.pb")); }).find("empty.pb: file = empty"), std::string::npos);
  const std::string bytes = serialize_dataset(small_dataset());
  write(path("trunc.pb"), bytes.substr(0, bytes.size() / 2));
  EXPECT_NE(error_of([&] { load_dataset(path("trunc.pb")); }).find("trunc.pb: "), std::string::npos);
  Dataset d = small_dataset();
  d.tip_position(1, 7) = std::nan("");
  EXPECT_EQ(error_of([&] { serialize_dataset(d); }), "dataset to write: tip_position[22] = nan: not finite");
  d = small_dataset();
  d.sample_period_s = -0.01;
  EXPECT_NE(error_of([&] { serialize_dataset(d); }).find("sample_period_s = -0.01"), std::string::npos);
  // a model file is not a dataset
  save_model_file(small_model(ModelKind::forward1), path("m.pb"));
  EXPECT_NE(error_of([&] { load_dataset(path("m.pb")); }).find("m.pb: "), std::string::npos);
}

// Found by libFuzzer (corpus: regression-sample-count-overflow.bin): n_samples x n_tendons of two uint32 counts
// near 2^32 overflowed the signed product (undefined behaviour) before the size check.
TEST_F(Files, HugeSampleAndTendonCountsAreRefusedWithoutOverflow) {
  const std::string bytes("\x08\x01\x18\xcd\xc9\xf7\xa8\x28\x20\xfd\xfd\xfd\xfd\xff\xff\xff\xff\x28", 18);
  const std::string e = error_of([&] { parse_dataset(bytes, "counts.pb"); });
  EXPECT_NE(e.find("counts.pb: tip_position = 0 values: expected n_samples x 3"), std::string::npos) << e;
}

// Issue 14, finding 5: a value the file's own ranges exclude is refused, naming the file, the sample, the tendon
// and the value (a dataset with flipped bytes used to load with a tension of -1.64 N in a 0-3 N dataset).
TEST_F(Files, DatasetValuesOutsideTheRangesTheFileDeclaresAreRefused) {
  const Dataset d = small_dataset();
  std::string bytes = serialize_dataset(d);
  // the sign bit of tau_5[0], found by its 8 little-endian bytes in the packed repeated field
  const double v = d.tension(0, 5);
  const std::string pattern(reinterpret_cast<const char*>(&v), sizeof v);
  const auto at = bytes.find(pattern);
  ASSERT_NE(at, std::string::npos);
  bytes[at + 7] = static_cast<char>(bytes[at + 7] | 0x80);
  write(path("flipped.pb"), bytes);
  std::ostringstream expected;
  expected << path("flipped.pb") << ": tension[15] (sample 5, tendon 0) = " << app::number(-v)
           << ": outside the declared range [tension_min[0], tension_max[0]] = [0, 2] N";
  EXPECT_EQ(error_of([&] { load_dataset(path("flipped.pb")); }), expected.str());
  Dataset high = small_dataset();
  high.tension(2, 59) = 2.5;
  EXPECT_NE(error_of([&] { serialize_dataset(high); }).find("tension[179] (sample 59, tendon 2) = 2.5: outside"),
            std::string::npos);

  // one bit flipped in each of 10 random bytes, 300 times: whatever still loads holds only values in its ranges
  const std::string good = serialize_dataset(d);
  std::uint64_t x = 88172645463325252ull;  // xorshift64
  const auto next = [&] { x ^= x << 13; x ^= x >> 7; x ^= x << 17; return x; };
  int loaded = 0, out_of_range = 0;  // out_of_range: refused only by the range check (they loaded before it)
  for (int trial = 0; trial < 300; ++trial) {
    std::string b = good;
    for (int k = 0; k < 10; ++k) b[next() % b.size()] ^= static_cast<char>(1u << (next() % 8));
    try {
      const Dataset back = parse_dataset(b, "flipped");
      ++loaded;
      for (Eigen::Index i = 0; i < back.n_samples(); ++i)
        for (Eigen::Index j = 0; j < back.n_tendons(); ++j) {
          EXPECT_GE(back.tension(j, i), back.tension_min[j]) << "trial " << trial;
          EXPECT_LE(back.tension(j, i), back.tension_max[j]) << "trial " << trial;
        }
      EXPECT_TRUE(back.tip_position.allFinite());
    } catch (const FileError& e) {
      if (std::string(e.what()).find("outside the declared range") != std::string::npos) ++out_of_range;
    }
  }
  EXPECT_GT(loaded, 0) << "no damaged file loaded: the check above checked nothing";
  EXPECT_GT(out_of_range, 0) << "no damaged file was refused for its range";
  std::printf("300 datasets with 10 flipped bits: %d load (every value in range), %d refused for a tension outside "
              "the declared range\n", loaded, out_of_range);
}

// Issue 14, finding 5, for model files: the training report's numbers lie in the ranges the format declares.
TEST_F(Files, ModelReportValuesOutsideTheirRangesAreRefused) {
  const std::string bytes = serialize_model(small_model(ModelKind::forward1));
  auto damaged = [&](auto&& damage) {
    pb::ModelFile f;
    f.ParseFromString(bytes);
    damage(f);
    write(path("bad.pb"), f.SerializeAsString());
    return error_of([&] { load_model_file(path("bad.pb")); });
  };
  const std::string p = path("bad.pb");
  EXPECT_EQ(damaged([](pb::ModelFile& f) { f.mutable_report()->set_train_mse(-1.64); }),
            p + ": report.train_mse = -1.64: must be finite and >= 0 (or NaN: an empty subset)");
  EXPECT_EQ(damaged([](pb::ModelFile& f) { f.mutable_report()->set_seconds(std::nan("")); }),
            p + ": report.seconds = nan: must be finite and >= 0");
  pb::ModelFile good;
  good.ParseFromString(bytes);
  const auto epochs = good.report().epochs();
  EXPECT_EQ(damaged([](pb::ModelFile& f) { f.mutable_report()->set_best_epoch(f.report().epochs() + 1); }),
            p + ": report.best_epoch = " + std::to_string(epochs + 1) + ": exceeds report.epochs = " + std::to_string(epochs));
  EXPECT_EQ(damaged([](pb::ModelFile& f) { f.mutable_report()->mutable_history(0)->set_mu(-1e-3); }),
            p + ": report.history[0].mu = -0.001: must be finite and >= 0");
  EXPECT_EQ(damaged([](pb::ModelFile&) {}), "(no error)");
}

TEST_F(Files, ModelRoundTripKeepsEverything) {
  const TrainedModel m = small_model(ModelKind::forward2);
  save_model_file(m, path("f2.pb"));
  const TrainedModel back = load_model_file(path("f2.pb"));
  EXPECT_EQ(back.kind, ModelKind::forward2);
  EXPECT_EQ(back.net.weights(), m.net.weights());
  EXPECT_EQ(back.input_scaling.x_min, m.input_scaling.x_min);
  EXPECT_EQ(back.output_scaling.x_max, m.output_scaling.x_max);
  EXPECT_EQ(back.sample_period_s, 0.01);
  EXPECT_EQ(back.dataset_sha256, std::string(64, 'a'));
  EXPECT_EQ(back.report.epochs(), m.report.epochs());
  EXPECT_EQ(back.report.stop_reason(), m.report.stop_reason());
  const Regression r = make_regression(small_dataset(), ModelKind::forward2);
  EXPECT_EQ(back.predict(r.U), m.predict(r.U));
}

TEST_F(Files, CorruptTruncatedAndMismatchedModelsAreRefused) {
  const std::string bytes = serialize_model(small_model(ModelKind::inverse));
  write(path("garbage.pb"), "this is not a model file at all\n");
  EXPECT_NE(error_of([&] { load_model_file(path("garbage.pb")); }).find("garbage.pb: "), std::string::npos);
  // every truncation is refused
  for (std::size_t len : {bytes.size() - 1, bytes.size() - 9, bytes.size() / 2, std::size_t{10}}) {
    write(path("trunc.pb"), bytes.substr(0, len));
    EXPECT_NE(error_of([&] { load_model_file(path("trunc.pb")); }).find("trunc.pb: "), std::string::npos) << len;
  }
  save_model_file(small_model(ModelKind::inverse), path("inv.pb"));
  EXPECT_EQ(error_of([&] { load_model_file(path("inv.pb"), ModelKind::forward1); }),
            path("inv.pb") + ": kind = inverse: expected a forward1 model");
  EXPECT_NO_THROW(InverseModel::load(path("inv.pb")));
  save_model_file(small_model(ModelKind::forward1), path("f1.pb"));
  EXPECT_NE(error_of([&] { InverseModel::load(path("f1.pb")); }).find("kind = forward1: expected an inverse model"), std::string::npos);

  // field-level damage through the Protobuf message
  auto damaged = [&](auto&& damage) {
    pb::ModelFile f;
    f.ParseFromString(bytes);
    damage(f);
    write(path("bad.pb"), f.SerializeAsString());
    return error_of([&] { load_model_file(path("bad.pb")); });
  };
  const std::string p = path("bad.pb");
  EXPECT_EQ(damaged([](pb::ModelFile& f) { f.mutable_network()->set_w1(4, std::nan("")); }),
            p + ": network.w1[4] = nan: not finite");
  EXPECT_EQ(damaged([](pb::ModelFile& f) { f.mutable_network()->mutable_b2()->RemoveLast(); }),
            p + ": network.b2 = 2 values: expected 3");
  EXPECT_EQ(damaged([](pb::ModelFile& f) { f.set_sample_period_s(0.0); }), p + ": sample_period_s = 0: must be finite and > 0");
  EXPECT_EQ(damaged([](pb::ModelFile& f) { f.mutable_layout()->set_inputs(3, "tau_i.0"); }),
            p + ": layout.inputs[3] = 'tau_i.0': an inverse model has 'x_i+1.x' there");
  EXPECT_EQ(damaged([](pb::ModelFile& f) { f.mutable_layout()->set_n_tendons(4); }),
            p + ": layout.outputs = 3 names: an inverse model has 4");
  EXPECT_EQ(damaged([](pb::ModelFile& f) { f.mutable_input_scaling()->set_x_min(0, 1e9); }).substr(0, p.size() + 27),
            p + ": input_scaling.x_min[0] = ");
  EXPECT_EQ(damaged([](pb::ModelFile& f) { f.set_kind(pb::MODEL_KIND_UNSPECIFIED); }),
            p + ": kind = 0: expected FORWARD1, FORWARD2, INVERSE or INVERSE2");
  EXPECT_EQ(damaged([](pb::ModelFile& f) { f.set_format_version(2); }),
            p + ": format_version = 2: expected 1 (not a model file, or another version)");
  EXPECT_EQ(damaged([](pb::ModelFile& f) { f.set_dataset_sha256("xyz"); }),
            p + ": dataset_sha256 = 'xyz': expected 64 lower-case hex digits");
  EXPECT_EQ(damaged([](pb::ModelFile& f) { f.mutable_network()->set_n_hidden(0); }),
            p + ": network.n_hidden = 0: must be in [1, 100000]");
}

TEST_F(Files, ControllerPeriodMustMatchTheModel) {
  const TrainedModel m = small_model(ModelKind::inverse);
  EXPECT_NO_THROW(check_sample_period(m, 0.01, "controller"));
  EXPECT_EQ(error_of([&] { check_sample_period(m, 0.02, "controller"); }),
            "controller: sample_period_s = 0.01: the inverse model was trained at this period and cannot be used at "
            "period 0.02 s");
}

}  // namespace
}  // namespace softloop::learn

namespace softloop::learn {
namespace {

TEST(DatasetBuilder, AccumulatesSamplesInOrderAndRefusesBadOnes) {
  DatasetBuilder b(0.01, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Constant(2, 3.0), "builder test");
  EXPECT_THROW(b.finish(), FileError);  // fewer than 2 samples
  b.add(Eigen::Vector2d(1.0, 2.0), Eigen::Vector3d(0.1, 0.2, 0.3));
  b.add(Eigen::Vector2d(1.5, 2.5), Eigen::Vector3d(0.4, 0.5, 0.6));
  EXPECT_THROW(b.add(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(b.add(Eigen::Vector2d(std::nan(""), 1), Eigen::Vector3d::Zero()), std::invalid_argument);
  const Dataset d = b.finish();
  ASSERT_EQ(d.n_samples(), 2);
  EXPECT_EQ(d.tension(1, 1), 2.5);
  EXPECT_EQ(d.tip_position(2, 0), 0.3);
  EXPECT_EQ(d.source, "builder test");
  EXPECT_THROW(DatasetBuilder(0.0, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2), ""), std::invalid_argument);
}

}  // namespace
}  // namespace softloop::learn
