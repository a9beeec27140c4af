#pragma once
// The value of a numeric axis at which one phase's metric reaches another's (Crossing, idl/experiment.proto):
// e.g. the sensing + actuation latency at which a law's closed loop stops beating its open loop. Checked against
// the experiment before anything runs; computed from the results table by every report (run and report DIR...).
//
// Per combination of the other axes' values, at each axis value v (ascending):
//   m_phase(v), m_versus(v)   means of the metric over the successful runs (repeats) of the two phases
//   d(v) = m_phase(v) - m_versus(v)
//   v* = v_i + (v_(i+1) - v_i) * (-d_i) / (d_(i+1) - d_i)   at the first i + 1 where d >= 0 (d_i < 0)

#include <string>
#include <vector>

#include <proto/experiment.pb.h>
#include <proto/scenario.pb.h>

#include "experiment/results.hpp"

namespace softloop::experiment {

// A command-line crossing: "AXIS:PHASE:VERSUS_PHASE[:METRIC]". Throws AxisError naming the text.
Crossing parse_crossing(const std::string& text);

// The axis' values as numbers, in grid order: a factor axis' factors, a levels axis' labels. Throws AxisError
// "`where` = AXIS: value "V" is not a number".
std::vector<double> axis_numbers(const AxisRecord& axis, const std::string& where);

// Refuses, naming the origin, the field and the value: an axis that is not one of the experiment's, an axis with
// fewer than two values, a value that is not a number or given twice, a phase the base scenario does not have,
// the same phase twice, a metric that is not a numeric PhaseSummary field, a scale without a name or <= 0.
void check_crossings(const Experiment& e, const scenario::Scenario& base, const std::string& origin);

// The crossing from the results table (results_table). Throws std::runtime_error naming the field and the value
// when the table has no such axis, no column of the metric, no run of either phase, or no successful run of a
// phase with the metric.
CrossingResult compute_crossing(const Crossing& c, const ExperimentRecord& record, const Table& table);

// report.md's section: per crossing a table, one row per combination of the other axes: the crossing (and the
// scaled value), then mean(phase) / mean(versus) at each axis value.
std::string crossings_markdown(const ExperimentRecord& record);

// crossings.csv: one row per crossing x combination x axis value: crossing_axis, phase, versus_phase, metric, every
// axis of the experiment (the crossing's own axis holds the value), phase_mean, versus_mean, phase_n, versus_n,
// status, crossing, scaled_name, scaled_crossing.
Table crossings_table(const ExperimentRecord& record);

}  // namespace softloop::experiment
