#include "record/export.hpp"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "app/atomic_file.hpp"
#include "introspect/sample_decoder.hpp"
#include "introspect/type_description.hpp"

namespace softloop::record {

std::string csv_file_name(const std::string& topic) {
  std::string f = topic;
  std::replace(f.begin(), f.end(), '/', '_');
  return f + ".csv";
}

std::vector<ExportedTopic> export_csv(const Store& store, const std::string& dir, const std::vector<std::string>& only) {
  std::filesystem::create_directories(dir);
  std::vector<ExportedTopic> out;
  for (const TopicRow& t : store.topics()) {
    if (!only.empty() && std::find(only.begin(), only.end(), t.name) == only.end()) continue;
    const std::string what = store.path() + ": topics.type_description of " + t.name;
    const auto type = introspect::from_json(t.type_description, what);
    std::unique_ptr<introspect::SampleDecoder> decoder;
    try {
      decoder = std::make_unique<introspect::SampleDecoder>(type);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(what + ": " + e.what());
    }
    ExportedTopic e{t.name, (std::filesystem::path(dir) / csv_file_name(t.name)).string()};
    app::AtomicFile file(e.file);
    std::ostream& csv = file.stream();
    csv << "reception_timestamp_ns,source_timestamp_ns,writer_guid,sequence_number";
    for (const auto& c : introspect::column_names(type)) csv << ',' << introspect::csv_cell(c);
    csv << '\n';
    store.for_each(t.id, [&](const MessageRow& m) {
      introspect::DecodedSample s;
      try {
        s = decoder->decode(m.data);
      } catch (const std::invalid_argument&) {
        ++e.undecodable;
        return;
      }
      csv << m.reception_timestamp << ',' << m.source_timestamp << ',' << m.writer_guid << ',' << m.sequence_number;
      for (const auto& f : s.fields) csv << ',' << introspect::csv_cell(f.text);
      csv << '\n';
      ++e.rows;
    });
    file.commit();
    out.push_back(e);
  }
  for (const auto& name : only) {
    if (std::none_of(out.begin(), out.end(), [&](const ExportedTopic& e) { return e.topic == name; })) {
      throw std::runtime_error(store.path() + ": --topics names " + name + ", which is not in the recording");
    }
  }
  return out;
}

}  // namespace softloop::record
