// The store, its schema and the CSV export without DDS: samples serialized by the generated code, stored with a
// type description taken from the generated TypeObject, read back and exported to the exact values.
#include "record/store.hpp"

#include <filesystem>
#include <fstream>

#include <dds/softloop.h>
#include <dds/softloopPubSubTypes.h>
#include <fastrtps/types/TypeObjectFactory.h>
#include <gtest/gtest.h>

#include "../serialized.hpp"
#include <unistd.h>

#include "app/csv.hpp"
#include "introspect/type_description.hpp"
#include "record/export.hpp"
#include "record/recorder.hpp"

// From the generated <dds/softloopTypeObject.h>, which is not included: it says `using namespace
// eprosima::fastrtps::types`, whose operator== templates make Protobuf's headers ambiguous.
void registersoftloopTypes();

namespace softloop::record {
namespace {

namespace fs = std::filesystem;
namespace t = eprosima::fastrtps::types;

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("softloop-record-test-" + std::to_string(getpid()));
  TempDir() { fs::remove_all(path); fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

std::string pose_type_json() {
  registersoftloopTypes();
  auto* f = t::TypeObjectFactory::get_instance();
  const std::string name = "softloop::msg::PoseMeasurement";
  const t::TypeIdentifier* id = f->get_type_identifier_trying_complete(name);
  return introspect::to_json(introspect::describe(f->build_dynamic_type(name, id, f->get_type_object(id))));
}

std::vector<std::uint8_t> pose_bytes(std::uint64_t i) {
  msg::PoseMeasurement p;
  p.robot_id(i % 2 ? "arm1" : "arm0");
  p.seq(i);
  p.sample_time_ns(static_cast<std::int64_t>(i) * 10'000'000);
  p.delivery_time_ns(static_cast<std::int64_t>(i) * 10'000'000 + 5'000'000);
  p.position({static_cast<double>(i) / 3.0, -0.1 * static_cast<double>(i), 1e-17});
  return test_support::serialized<msg::PoseMeasurementPubSubType>(p);
}

TEST(Store, RecordsAndReadsBackEveryColumnAndExportsExactValues) {
  TempDir dir;
  const std::string db = (dir.path / "r.db").string();
  {
    Store s(db, Store::Mode::create);
    const auto id = s.add_topic({0, "softloop/PoseMeasurement", "softloop::msg::PoseMeasurement", pose_type_json(), "RELIABLE"});
    s.begin();
    for (std::uint64_t i = 0; i < 10; ++i) {
      MessageRow m{id, "", "01.0f.aa", static_cast<std::int64_t>(i + 1), 1000 + static_cast<std::int64_t>(i),
                   2000 + static_cast<std::int64_t>(i), static_cast<std::int64_t>(i) * 10'000'000, pose_bytes(i)};
      m.robot_id = i % 2 ? "arm1" : "arm0";
      s.add(m);
    }
    s.add(GapRow{id, "01.0f.aa", 11, 12, 3000});
    s.commit();
    EXPECT_THROW(Store(db, Store::Mode::create), std::runtime_error);  // never overwrites
  }
  const Store s(db, Store::Mode::read);
  ASSERT_EQ(s.topics().size(), 1u);
  const auto counts = s.counts();
  EXPECT_EQ(counts[0].messages, 10);
  EXPECT_EQ(counts[0].writers, 1);
  std::vector<MessageRow> rows;
  s.for_each(s.topics()[0].id, [&](const MessageRow& m) { rows.push_back(m); });
  ASSERT_EQ(rows.size(), 10u);
  EXPECT_EQ(rows[3].robot_id, "arm1");
  EXPECT_EQ(rows[3].sequence_number, 4);
  EXPECT_EQ(rows[3].source_timestamp, 1003);
  EXPECT_EQ(rows[3].reception_timestamp, 2003);
  EXPECT_EQ(rows[3].sim_time, 30'000'000);
  EXPECT_EQ(rows[3].data, pose_bytes(3));
  const auto summary = summarize(db);
  EXPECT_EQ(summary.total_messages(), 10);
  EXPECT_EQ(summary.gaps(), 1);
  EXPECT_EQ(summary.lost(), 2);

  const auto exported = export_csv(s, (dir.path / "csv").string(), {});
  ASSERT_EQ(exported.size(), 1u);
  EXPECT_EQ(exported[0].rows, 10);
  EXPECT_EQ(exported[0].file, (dir.path / "csv" / "softloop_PoseMeasurement.csv").string());
  std::ifstream in(exported[0].file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "reception_timestamp_ns,source_timestamp_ns,writer_guid,sequence_number,robot_id,seq,sample_time_ns,"
                  "delivery_time_ns,position[0],position[1],position[2]");
  for (int i = 0; i < 10; ++i) {
    std::getline(in, line);
    const auto c = app::split_csv_line(line);
    ASSERT_EQ(c.size(), 11u);
    EXPECT_EQ(c[0], std::to_string(2000 + i));
    EXPECT_EQ(c[4], i % 2 ? "arm1" : "arm0");
    EXPECT_EQ(std::stod(c[8]), static_cast<double>(i) / 3.0);
    EXPECT_EQ(std::stod(c[9]), -0.1 * static_cast<double>(i));
    EXPECT_EQ(c[10], "1.0000000000000001e-17");
  }
  EXPECT_THROW(export_csv(s, (dir.path / "csv2").string(), {"softloop/Nothing"}), std::runtime_error);
}

TEST(Store, RefusesFilesThatAreNotRecordings) {
  TempDir dir;
  const std::string f = (dir.path / "x.db").string();
  std::ofstream(f) << "not sqlite";
  EXPECT_THROW(Store(f, Store::Mode::read), std::runtime_error);
  EXPECT_THROW(Store((dir.path / "missing.db").string(), Store::Mode::read), std::runtime_error);
}

TEST(Recorder, TopicFilters) {
  EXPECT_TRUE(topic_matches({}, "anything"));
  EXPECT_TRUE(topic_matches({"PoseMeasurement"}, "softloop/PoseMeasurement"));
  EXPECT_TRUE(topic_matches({"probe/Reading"}, "probe/Reading"));
  EXPECT_FALSE(topic_matches({"PoseMeasurement"}, "probe/PoseMeasurement"));
}

}  // namespace
}  // namespace softloop::record
