// The crossing of two phases' metric along a numeric axis, on synthetic results tables: the interpolated value,
// the two ends of the grid, means over repeats, incomplete combinations, refusals naming the field and the value.
#include "experiment/crossing.hpp"

#include <gtest/gtest.h>

#include "experiment/field_path.hpp"

namespace softloop::experiment {
namespace {

// A record of two axes, latency (the crossing's) and noise, and a results table of its rows.
struct Synthetic {
  ExperimentRecord rec;
  Table table;
  Synthetic(const std::vector<std::string>& latencies, const std::vector<std::string>& noises) {
    rec.set_name("synthetic");
    rec.set_repeats(2);
    AxisRecord* a = rec.add_axes();
    a->set_name("latency_each_s");
    a->add_paths("defaults.sensing.latency_s");
    a->add_paths("defaults.controller.latency_s");
    for (const auto& l : latencies) a->add_values(l);
    AxisRecord* b = rec.add_axes();
    b->set_name("noise_sigma_m");
    for (const auto& n : noises) b->add_values(n);
    table.header = {"point", "repeat", "seed", "latency_each_s", "noise_sigma_m", "phase", "kind", "ok", "rms_error_m"};
  }
  void row(const std::string& latency, const std::string& noise, const std::string& phase, const std::string& rms,
           bool ok = true, int repeat = 0) {
    table.rows.push_back({"p", std::to_string(repeat), "1", latency, noise, phase, "track", ok ? "1" : "0", rms});
  }
};

Crossing closed_vs_open() {
  Crossing c;
  c.set_axis("latency_each_s");
  c.set_phase("closed_loop");
  c.set_versus_phase("open_loop");
  return c;
}

std::string refusal(const Crossing& c, const Synthetic& s) {
  try {
    compute_crossing(c, s.rec, s.table);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// Noise 0: closed 1, 2, 6, 8 against open 3 at 0, 0.01, 0.02, 0.04 (given out of order): d = -2, -1, +3, +5, so
// v* = 0.01 + 0.01 * 1 / (1 + 3) = 0.0125. Noise 0.0005: closed worse from the start. Noise 0.001: better throughout.
Synthetic three_cases() {
  Synthetic s({"0", "0.04", "0.01", "0.02"}, {"0", "0.0005", "0.001"});
  const std::vector<std::string> lat{"0", "0.01", "0.02", "0.04"};
  const std::vector<std::vector<std::string>> closed{{"0.5", "1.5"}, {"0", "4"}, {"5", "7"}, {"8", "8"}};
  for (std::size_t i = 0; i < lat.size(); ++i) {
    for (int r = 0; r < 2; ++r) {
      s.row(lat[i], "0", "closed_loop", closed[i][static_cast<std::size_t>(r)], true, r);
      s.row(lat[i], "0", "open_loop", "3", true, r);
      s.row(lat[i], "0.0005", "closed_loop", "4", true, r);
      s.row(lat[i], "0.0005", "open_loop", "3", true, r);
      s.row(lat[i], "0.001", "closed_loop", "1", true, r);
      s.row(lat[i], "0.001", "open_loop", "3", true, r);
    }
    s.row(lat[i], "0", "training", "", true);  // a phase without the metric
  }
  return s;
}

TEST(Crossing, InterpolatesBetweenTheLastValueBelowAndTheFirstAtOrAbove) {
  const Synthetic s = three_cases();
  Crossing c = closed_vs_open();
  c.set_scaled_name("loop_latency_s");
  c.set_scale(2);
  const CrossingResult r = compute_crossing(c, s.rec, s.table);
  EXPECT_EQ(r.crossing().metric(), "rms_error_m");
  ASSERT_EQ(r.rows_size(), 3);
  const CrossingRow& mid = r.rows(0);
  EXPECT_EQ(mid.axes().at("noise_sigma_m"), "0");
  EXPECT_EQ(mid.status(), "crossed");
  EXPECT_DOUBLE_EQ(mid.value(), 0.0125);
  EXPECT_DOUBLE_EQ(mid.scaled_value(), 0.025);
  ASSERT_EQ(mid.grid_size(), 4);
  const std::vector<std::string> ascending{"0", "0.01", "0.02", "0.04"};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(mid.grid(i).label(), ascending[static_cast<std::size_t>(i)]);
  // means over the two repeats: at 0.01 the repeats are 0 and 4 (repeat 1 alone would put the crossing below 0.01)
  EXPECT_DOUBLE_EQ(mid.grid(1).phase_mean(), 2);
  EXPECT_EQ(mid.grid(1).phase_n(), 2u);
  EXPECT_DOUBLE_EQ(mid.grid(0).phase_mean(), 1);
  EXPECT_DOUBLE_EQ(mid.grid(2).versus_mean(), 3);
}

TEST(Crossing, WorseAtTheSmallestValueAndBetterOverTheWholeGridAreTheirOwnCases) {
  const CrossingResult r = compute_crossing(closed_vs_open(), three_cases().rec, three_cases().table);
  ASSERT_EQ(r.rows_size(), 3);
  EXPECT_EQ(r.rows(1).axes().at("noise_sigma_m"), "0.0005");
  EXPECT_EQ(r.rows(1).status(), "below_grid");
  EXPECT_DOUBLE_EQ(r.rows(1).value(), 0);  // the bound: v* <= 0
  EXPECT_EQ(r.rows(2).status(), "above_grid");
  EXPECT_DOUBLE_EQ(r.rows(2).value(), 0.04);  // the bound: v* > 0.04
  EXPECT_FALSE(r.rows(2).has_scaled_value());  // no scaled_name
}

TEST(Crossing, AnEqualMeanIsTheCrossingAndFactorsAreTheAxisNumbers) {
  Synthetic s({"x1", "x2", "x4"}, {"0"});
  s.rec.mutable_axes(0)->set_factor(true);
  for (const auto& [lat, closed] : std::vector<std::pair<std::string, std::string>>{{"x1", "1"}, {"x2", "2"}, {"x4", "3"}}) {
    s.row(lat, "0", "closed_loop", closed);
    s.row(lat, "0", "open_loop", "3");
  }
  const CrossingResult r = compute_crossing(closed_vs_open(), s.rec, s.table);
  ASSERT_EQ(r.rows_size(), 1);
  EXPECT_EQ(r.rows(0).status(), "crossed");
  EXPECT_DOUBLE_EQ(r.rows(0).value(), 4);  // d = -2, -1, 0: v* = 2 + 2 * 1 / 1
}

TEST(Crossing, FailedRunsDoNotCountAndAValueWithoutARunLeavesTheRowIncomplete) {
  Synthetic s({"0", "0.01"}, {"0"});
  s.row("0", "0", "closed_loop", "1");
  s.row("0", "0", "closed_loop", "100", false, 1);  // failed: not averaged
  s.row("0", "0", "open_loop", "3");
  s.row("0.01", "0", "closed_loop", "5");
  s.row("0.01", "0", "open_loop", "", false);  // failed without a number
  const CrossingResult r = compute_crossing(closed_vs_open(), s.rec, s.table);
  ASSERT_EQ(r.rows_size(), 1);
  EXPECT_DOUBLE_EQ(r.rows(0).grid(0).phase_mean(), 1);
  EXPECT_EQ(r.rows(0).grid(0).phase_n(), 1u);
  EXPECT_EQ(r.rows(0).status(), "incomplete");
  EXPECT_FALSE(r.rows(0).has_value());
  EXPECT_EQ(r.rows(0).note(), "no successful run of open_loop at latency_each_s = 0.01");
  EXPECT_FALSE(r.rows(0).grid(1).has_versus_mean());
}

TEST(Crossing, AMissingPhaseOrMetricIsRefusedNamingTheFieldAndTheValue) {
  const Synthetic s = three_cases();
  Crossing c = closed_vs_open();
  c.set_phase("closed");
  EXPECT_EQ(refusal(c, s), "crossing.phase = \"closed\": no run in results.csv has this phase (phases: closed_loop, "
                           "open_loop, training)");
  c = closed_vs_open();
  c.set_versus_phase("open");
  EXPECT_NE(refusal(c, s).find("crossing.versus_phase = \"open\": no run in results.csv has this phase"), std::string::npos);
  c = closed_vs_open();
  c.set_metric("max_error_m");
  EXPECT_EQ(refusal(c, s), "crossing.metric = \"max_error_m\": not a column of results.csv");
  c = closed_vs_open();
  c.set_phase("training");
  EXPECT_EQ(refusal(c, s), "crossing.metric = \"rms_error_m\": no successful run of phase training has it");
  c = closed_vs_open();
  c.set_axis("rate_hz");
  EXPECT_EQ(refusal(c, s), "crossing.axis = \"rate_hz\": not an axis of the results (axes: latency_each_s, noise_sigma_m)");
  Synthetic named({"fast", "slow"}, {"0"});
  named.row("fast", "0", "closed_loop", "1");
  named.row("fast", "0", "open_loop", "1");
  EXPECT_EQ(refusal(closed_vs_open(), named),
            "crossing.axis = latency_each_s: value \"fast\" is not a number; a crossing needs a numeric axis");
}

TEST(Crossing, ReportTableAndCsvHoldARowPerCombinationWithTheMeansAtEveryValue) {
  const Synthetic s = three_cases();
  ExperimentRecord rec = s.rec;
  Crossing c = closed_vs_open();
  c.set_scaled_name("loop_latency_s");
  c.set_scale(2);
  *rec.add_crossing_results() = compute_crossing(c, rec, s.table);
  const std::string md = crossings_markdown(rec);
  EXPECT_NE(md.find("| noise_sigma_m | latency_each_s at the crossing | loop_latency_s | latency_each_s = 0 | "
                    "latency_each_s = 0.01 | latency_each_s = 0.02 | latency_each_s = 0.04 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 0 | 0.0125 | 0.025 | 1 / 3 | 2 / 3 | 6 / 3 | 8 / 3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.0005 | ≤ 0 (closed_loop ≥ open_loop already at the smallest value) | ≤ 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.001 | > 0.04 (closed_loop < open_loop over the whole grid) | > 0.08 |"), std::string::npos) << md;
  const Table t = crossings_table(rec);
  ASSERT_EQ(t.rows.size(), 12u);  // 3 combinations x 4 values
  EXPECT_EQ(t.header[4], "latency_each_s");
  EXPECT_EQ(t.rows[1], (std::vector<std::string>{"latency_each_s", "closed_loop", "open_loop", "rms_error_m", "0.01", "0", "2",
                                                 "3", "2", "2", "crossed", "0.0125", "loop_latency_s", "0.025"}));
  // a crossing the results could not give: its error instead of a table
  rec.mutable_crossing_results(0)->clear_rows();
  rec.mutable_crossing_results(0)->set_error("crossing.metric = \"x\": not a column of results.csv");
  EXPECT_NE(crossings_markdown(rec).find("Not computed: crossing.metric = \"x\""), std::string::npos);
}

TEST(Crossing, CommandLineFormIsAxisPhaseVersusAndAnOptionalMetric) {
  Crossing c = parse_crossing("defaults.controller.latency_s:closed_loop:open_loop");
  EXPECT_EQ(c.axis(), "defaults.controller.latency_s");
  EXPECT_EQ(c.phase(), "closed_loop");
  EXPECT_EQ(c.versus_phase(), "open_loop");
  EXPECT_EQ(c.metric(), "");
  EXPECT_EQ(parse_crossing("a:b:c:max_error_m").metric(), "max_error_m");
  EXPECT_THROW(parse_crossing("a:b"), AxisError);
  EXPECT_THROW(parse_crossing("a::c"), AxisError);
  EXPECT_THROW(parse_crossing("a:b:c:"), AxisError);
  EXPECT_THROW(parse_crossing("a:b:c:d:e"), AxisError);
}

}  // namespace
}  // namespace softloop::experiment
