// softloop-record: every sample of a DDS domain's topics into SQLite (record/recorder.hpp, record/store.hpp).
//   softloop-record --domain N --out FILE.db [--topics A,B] [--duration S] [--ready-file F]   record until SIGINT/SIGTERM
//   softloop-record info FILE.db                                            topics, types, counts, gaps
//   softloop-record export FILE.db --csv DIR [--topics A,B]                 one CSV per topic
// The last stdout line is a JSON summary (introspect.RecordSummary of idl/introspect.proto).
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <google/protobuf/util/json_util.h>

#include "app/logging.hpp"
#include "app/shutdown.hpp"
#include "introspect/type_description.hpp"
#include "record/export.hpp"
#include "record/recorder.hpp"
#include "record/store.hpp"

// From the generated <dds/softloopTypeObject.h>, which is not included: it says `using namespace
// eprosima::fastrtps::types`, whose operator== templates make Protobuf's headers ambiguous.
void registersoftloopTypes();

using namespace softloop;

namespace {

void print_json(const google::protobuf::Message& m) {
  std::string out;
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  o.always_print_primitive_fields = true;
  (void)google::protobuf::util::MessageToJsonString(m, &out, o);
  std::printf("%s\n", out.c_str());
  std::fflush(stdout);
}

int info(const std::string& file) {
  const record::Store store(file, record::Store::Mode::read);
  const auto counts = store.counts();
  const auto topics = store.topics();
  for (std::size_t i = 0; i < topics.size(); ++i) {
    const auto& t = topics[i];
    std::printf("topic %s: %lld messages, %lld bytes, %lld writers; reader %s\n", t.name.c_str(),
                static_cast<long long>(counts[i].messages), static_cast<long long>(counts[i].bytes),
                static_cast<long long>(counts[i].writers), t.qos.c_str());
    std::printf("%s", introspect::to_idl(introspect::from_json(t.type_description, file + ": " + t.name)).c_str());
  }
  for (const auto& g : store.gaps()) {
    std::printf("gap: topic %lld writer %s sequence numbers %lld..%lld\n", static_cast<long long>(g.topic_id),
                g.writer_guid.c_str(), static_cast<long long>(g.first_missing), static_cast<long long>(g.last_missing));
  }
  print_json(record::summarize(file));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"softloop-record: record every sample of a DDS domain into SQLite; inspect and export recordings"};
  cli.require_subcommand(0, 1);
  std::string log_level = "warn";
  record::RecorderOptions o;
  std::string info_file, export_file, csv_dir;
  std::vector<std::string> export_topics;
  app::add_log_level_option(cli, log_level);
  cli.add_option("--domain", o.domain_id, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  auto* out = cli.add_option("--out", o.out, "recording file (.db, must not exist)");
  cli.add_option("--topics", o.topics, "topics to record (default: all), e.g. softloop/RobotState,PoseMeasurement")->delimiter(',');
  cli.add_option("--security", o.security_dir, "DDS Security identity folder (deploy/security/make-security.sh), e.g. SEC/record")
      ->check(CLI::ExistingDirectory);
  cli.add_option("--ready-file", o.ready_file, "exists while recording: written once on the domain, removed at the end");
  cli.add_option("--duration", o.duration_s, "[s] record this long (default: until SIGINT/SIGTERM)")->check(CLI::NonNegativeNumber);
  auto* info_cmd = cli.add_subcommand("info", "topics, types, message counts and gaps of a recording");
  info_cmd->add_option("file", info_file, "recording")->required()->check(CLI::ExistingFile);
  auto* export_cmd = cli.add_subcommand("export", "one CSV per topic, with the type's field names as columns");
  export_cmd->add_option("file", export_file, "recording")->required()->check(CLI::ExistingFile);
  export_cmd->add_option("--csv", csv_dir, "folder for the CSV files")->required();
  export_cmd->add_option("--topics", export_topics, "only these topics")->delimiter(',');
  CLI11_PARSE(cli, argc, argv);

  try {
    app::init_logging("record", log_level);
    if (info_cmd->parsed()) return info(info_file);
    if (export_cmd->parsed()) {
      const record::Store store(export_file, record::Store::Mode::read);
      introspect::RecordSummary s;
      s.set_file(export_file);
      for (const auto& e : record::export_csv(store, csv_dir, export_topics)) {
        std::printf("%s: %lld rows -> %s%s\n", e.topic.c_str(), static_cast<long long>(e.rows), e.file.c_str(),
                    e.undecodable ? (" (" + std::to_string(e.undecodable) + " undecodable samples skipped)").c_str() : "");
        (*s.mutable_messages())[e.topic] = e.rows;
        s.set_total_messages(s.total_messages() + e.rows);
      }
      print_json(s);
      return 0;
    }
    if (out->count() == 0) {
      std::fprintf(stderr, "softloop-record: --out FILE.db is required to record (or: info FILE, export FILE --csv DIR)\n");
      return 2;
    }
    app::install_stop_handlers();
    registersoftloopTypes();  // nested types of softloop's own messages (see softloop-topic)
    for (int i = 0; i < argc; ++i) o.command += (i ? " " : "") + std::string(argv[i]);
    const auto summary = record::record(o, [] { return app::stop_requested(); }, &std::cerr);
    print_json(summary);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "softloop-record: %s\n", e.what());
    return 2;
  }
}
