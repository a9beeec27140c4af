#pragma once
// softloop-record export: one CSV per recorded topic, decoded from the stored type description (no generated
// code needed). Columns: reception_timestamp_ns, source_timestamp_ns, writer_guid, sequence_number, then the
// type's fields (introspect::column_names: "position[0]", a sequence in one cell, space separated), values
// exact (introspect/sample_text.hpp). File name: the topic with '/' replaced by '_', e.g. softloop_RobotState.csv.

#include <string>
#include <vector>

#include "record/store.hpp"

namespace softloop::record {

struct ExportedTopic {
  std::string topic;
  std::string file;
  std::int64_t rows = 0;
  std::int64_t undecodable = 0;  // stored samples that do not decode with the stored type (skipped, counted)
};

// Writes into `dir` (created if missing) every topic, or only those named in `topics`. Throws
// std::runtime_error naming the file or the topic.
std::vector<ExportedTopic> export_csv(const Store& store, const std::string& dir, const std::vector<std::string>& topics);

std::string csv_file_name(const std::string& topic);

}  // namespace softloop::record
