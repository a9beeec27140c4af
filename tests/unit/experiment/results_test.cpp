// results.csv, report.md and the merging of folders where parts of one experiment ran.
#include "experiment/results.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "../orchestrate/temp_dir.hpp"
#include "orchestrate/summary.hpp"

namespace softloop::experiment {
namespace {

using orchestrate::test::TempDir;

// A softloop-run summary.json with one TRACK phase of the given RMS error (or a failure).
std::string summary(bool ok, double rms) {
  run_summary::RunSummary run;
  run.set_ok(ok);
  if (!ok) run.set_error("phase closed_loop: process controller (pid 7) exited with code 3");
  run.add_phases("closed_loop");
  run_summary::PhaseSummary p;
  p.set_kind("track");
  p.set_ok(ok);
  p.set_wall_seconds(2);
  if (ok) p.set_rms_error_m(rms);
  (*(*p.mutable_processes())["controller"].mutable_report()->mutable_counters())["steps"] = 40;
  return orchestrate::summary_json(run, {p});
}

// A summary.json with a closed-loop and an open-loop TRACK phase of the given RMS errors.
std::string two_phases(double closed_rms, double open_rms) {
  run_summary::RunSummary run;
  run.set_ok(true);
  std::vector<run_summary::PhaseSummary> phases;
  for (const auto& [name, rms] : {std::pair<const char*, double>{"closed_loop", closed_rms}, {"open_loop", open_rms}}) {
    run.add_phases(name);
    run_summary::PhaseSummary p;
    p.set_kind("track");
    p.set_ok(true);
    p.set_rms_error_m(rms);
    phases.push_back(p);
  }
  return orchestrate::summary_json(run, phases);
}

ExperimentRecord record(const std::vector<std::string>& latencies) {
  ExperimentRecord r;
  r.set_name("latency");
  r.set_repeats(1);
  r.add_metrics("rms_error_m");
  AxisRecord* a = r.add_axes();
  a->set_name("latency");
  a->add_paths("defaults.controller.latency_s");
  for (const auto& l : latencies) a->add_values(l);
  for (std::size_t i = 0; i < latencies.size(); ++i) {
    PointRecord* p = r.add_points();
    p->set_id("p000" + std::to_string(i) + "-r0");
    p->set_index(static_cast<unsigned>(i));
    p->set_seed(1);
    (*p->mutable_axes())["latency"] = latencies[i];
    p->set_dir("points/" + p->id() + "/run");
    p->set_scenario("points/" + p->id() + "/scenario.pbtxt");
    p->set_log("points/" + p->id() + "/softloop-run.log");
    p->set_status("pending");
  }
  return r;
}

TEST(Results, TableHasARowPerPointAndPhaseWithEveryMetricAndCounter) {
  TempDir dir("experiment-results");
  ExperimentRecord r = record({"0", "0.02", "0.05"});
  dir.file("points/p0000-r0/run/summary.json", summary(true, 0.001));
  dir.file("points/p0001-r0/run/summary.json", summary(false, 0));
  refresh_statuses(r, dir.path.string());
  EXPECT_EQ(r.points(0).status(), "done");
  EXPECT_EQ(r.points(1).status(), "failed");
  EXPECT_NE(r.points(1).error().find("controller"), std::string::npos);
  EXPECT_EQ(r.points(2).status(), "pending");
  EXPECT_EQ(r.points_done(), 1u);
  EXPECT_EQ(r.points_failed(), 1u);
  const Table t = results_table(r, dir.path.string());
  EXPECT_EQ(t.header[0], "point");
  EXPECT_EQ(t.header[3], "latency");
  EXPECT_NE(std::find(t.header.begin(), t.header.end(), "rms_error_m"), t.header.end());
  EXPECT_EQ(t.header.back(), "controller.steps");
  ASSERT_EQ(t.rows.size(), 3u);  // the failed point keeps its phase row; the pending one has an empty row
  EXPECT_EQ(t.rows[0][4], "closed_loop");
  EXPECT_EQ(t.rows[0][6], "1");
  const auto rms = std::find(t.header.begin(), t.header.end(), "rms_error_m") - t.header.begin();
  EXPECT_EQ(t.rows[0][rms], "0.001");
  EXPECT_EQ(t.rows[1][6], "0");
  EXPECT_EQ(t.rows[1][rms], "");
  EXPECT_EQ(t.rows[0].back(), "40");
  const std::string md = report_markdown(r, t);
  EXPECT_NE(md.find("| 0 | closed_loop | 0.001 | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("`p0001-r0` failed: phase closed_loop: process controller"), std::string::npos) << md;
}

TEST(Results, ReportMergesTwoPartialFolders) {
  TempDir a("experiment-merge-a"), b("experiment-merge-b"), out("experiment-merge-out");
  ExperimentRecord ra = record({"0", "0.05"}), rb = record({"0", "0.05"});
  a.file("points/p0000-r0/run/summary.json", summary(true, 0.001));  // a ran point 0
  b.file("points/p0001-r0/run/summary.json", summary(true, 0.004));  // b ran point 1
  a.file("experiment.json", record_json(ra));
  b.file("experiment.json", record_json(rb));
  ExperimentRecord m = merge_records({a.path.string(), b.path.string()}, out.path.string());
  EXPECT_EQ(m.points_total(), 2u);
  EXPECT_EQ(m.points_done(), 2u);
  EXPECT_TRUE(m.ok());
  write_results(m, out.path.string(), {});
  const Table t = results_table(read_record(out.path.string()), out.path.string());
  ASSERT_EQ(t.rows.size(), 2u);
  const auto rms = std::find(t.header.begin(), t.header.end(), "rms_error_m") - t.header.begin();
  EXPECT_EQ(t.rows[0][rms], "0.001");
  EXPECT_EQ(t.rows[1][rms], "0.004");
  EXPECT_TRUE(std::filesystem::exists(out / "results.csv"));
  EXPECT_TRUE(std::filesystem::exists(out / "report.md"));
  // folders of another experiment are refused
  ExperimentRecord other = record({"0", "0.1"});
  b.file("experiment.json", record_json(other));
  try {
    merge_records({a.path.string(), b.path.string()}, out.path.string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("holds another experiment"), std::string::npos) << e.what();
  }
}

TEST(Results, RunAndMergedReportsGiveTheCrossing) {
  TempDir a("experiment-crossing-a"), b("experiment-crossing-b"), out("experiment-crossing-out");
  ExperimentRecord r = record({"0", "0.02", "0.05"});
  Crossing* c = r.add_crossings();
  c->set_axis("latency");
  c->set_phase("closed_loop");
  c->set_versus_phase("open_loop");
  // closed 1, 2, 4 mm against open 3 mm: d = -1, -1, +1 mm, the crossing halfway between 0.02 and 0.05 s
  a.file("points/p0000-r0/run/summary.json", two_phases(0.001, 0.003));
  a.file("points/p0001-r0/run/summary.json", two_phases(0.002, 0.003));
  b.file("points/p0002-r0/run/summary.json", two_phases(0.004, 0.003));
  a.file("experiment.json", record_json(r));
  b.file("experiment.json", record_json(r));
  // a alone: the third value has no run yet
  ExperimentRecord ra = read_record(a.path.string());
  refresh_statuses(ra, a.path.string());
  write_results(ra, a.path.string(), {});
  ASSERT_EQ(ra.crossing_results_size(), 1);
  ASSERT_EQ(ra.crossing_results(0).rows_size(), 1);
  EXPECT_EQ(ra.crossing_results(0).rows(0).status(), "incomplete");
  // merged: every value
  ExperimentRecord m = merge_records({a.path.string(), b.path.string()}, out.path.string());
  write_results(m, out.path.string(), {});
  const ExperimentRecord back = read_record(out.path.string());
  ASSERT_EQ(back.crossing_results_size(), 1);
  ASSERT_EQ(back.crossing_results(0).rows_size(), 1);
  EXPECT_EQ(back.crossing_results(0).rows(0).status(), "crossed");
  EXPECT_DOUBLE_EQ(back.crossing_results(0).rows(0).value(), 0.035);
  std::ifstream md(out / "report.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("## Crossings"), std::string::npos) << text;
  EXPECT_NE(text.find("| 0.035 | 0.001 / 0.003 | 0.002 / 0.003 | 0.004 / 0.003 |"), std::string::npos) << text;
  EXPECT_TRUE(std::filesystem::exists(out / "crossings.csv"));
  // the results lack the phase: the crossing keeps the error, the rest of the report is written
  m.mutable_crossings(0)->set_phase("delayed");
  write_results(m, out.path.string(), {});
  ASSERT_EQ(m.crossing_results_size(), 1);
  EXPECT_EQ(m.crossing_results(0).error(),
            "crossing.phase = \"delayed\": no run in results.csv has this phase (phases: closed_loop, open_loop)");
}

}  // namespace
}  // namespace softloop::experiment
