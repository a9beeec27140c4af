// Real Fast DDS in one process (a private domain from the pid): the conversions keep every field and refuse
// what the wire types cannot hold, the XML profiles load and agree with the QoS in code, and a lockstep run
// over DDS gives exactly the states of the same run over the in-memory bus.
#include <unistd.h>

#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <gtest/gtest.h>

#include "../../unit/cosim/lag_plant.hpp"
#include "cosim/clock_master.hpp"
#include "cosim/in_memory_bus.hpp"
#include "cosim/participant.hpp"
#include "dds/convert.hpp"
#include "dds/domain_probe.hpp"
#include "dds/dds_transport.hpp"
#include "dds/qos.hpp"
#include "orchestrate/domain.hpp"

namespace softloop::dds {
namespace {

using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;

TEST(DdsConvert, EveryFieldSurvivesTheRoundTrip) {
  cosim::Clock c;
  c.robot_id = "arm7";
  c.step = 12;
  c.sim_time_ns = 120'000'000;
  c.step_ns = 10'000'000;
  c.lockstep = false;
  c.end_of_run = true;
  c.state_count = 13;
  c.roster = {{"sensing", 1, 0x1, 0x2, {1, 2, 3, 4, 5}}, {"controller", 2, 0x1a, 0x4, {6, 7, 8, 9, 10}}};
  const cosim::Clock back = from_idl(to_idl(c));
  EXPECT_EQ(back.robot_id, "arm7");
  EXPECT_EQ(back.step, 12u);
  EXPECT_EQ(back.sim_time_ns, 120'000'000);
  EXPECT_FALSE(back.lockstep);
  EXPECT_TRUE(back.end_of_run);
  EXPECT_EQ(back.state_count, 13u);
  ASSERT_EQ(back.roster.size(), 2u);
  EXPECT_EQ(back.roster[1].name, "controller");
  EXPECT_EQ(back.roster[1].stage, 2);
  EXPECT_EQ(back.roster[1].inputs, 0x1a);
  EXPECT_EQ(back.roster[1].outputs, 0x4);
  EXPECT_EQ(back.roster[1].counts, (cosim::TopicCounts{6, 7, 8, 9, 10}));

  cosim::RobotState s;
  s.robot_id = "arm7";
  s.seq = 3;
  s.sim_time_ns = -5;
  s.q = {1, 2, 3};
  s.q_dot = {4, 5, 6};
  s.tip_position = {0.1, 0.2, 0.3};
  s.tip_orientation = {0.5, 0.5, 0.5, 0.5};
  s.tension = {1.5, 0, 3};
  s.solver_status = cosim::SolverStatus::non_finite;
  s.solver_message = "NaN in q";
  s.outside_model_domain = true;
  const cosim::RobotState sb = from_idl(to_idl(s));
  EXPECT_EQ(sb.q, s.q);
  EXPECT_EQ(sb.q_dot, s.q_dot);
  EXPECT_EQ(sb.tip_position, s.tip_position);
  EXPECT_EQ(sb.tip_orientation, s.tip_orientation);
  EXPECT_EQ(sb.tension, s.tension);
  EXPECT_EQ(sb.solver_status, cosim::SolverStatus::non_finite);
  EXPECT_EQ(sb.solver_message, "NaN in q");
  EXPECT_TRUE(sb.outside_model_domain);

  cosim::Status st;
  st.robot_id = "arm7";
  st.participant = "physics";
  st.stage = -1;
  st.inputs = 0x4;
  st.outputs = 0x1;
  st.state = cosim::ParticipantState::failed;
  st.commands_rejected = 4;
  st.message = "why";
  const cosim::Status stb = from_idl(to_idl(st));
  EXPECT_EQ(stb.stage, -1);
  EXPECT_EQ(stb.inputs, 0x4);
  EXPECT_EQ(stb.outputs, 0x1);
  EXPECT_EQ(stb.state, cosim::ParticipantState::failed);
  EXPECT_EQ(stb.commands_rejected, 4u);
  EXPECT_EQ(stb.message, "why");
}

TEST(DdsConvert, RefusesWhatTheWireTypeCannotHold) {
  cosim::TendonCommand c;
  c.robot_id = "arm0";
  c.tension.assign(17, 1.0);
  try {
    to_idl(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("TendonCommand.tension: 17 values, at most 16"), std::string::npos) << e.what();
  }
  c.tension = {1.0};
  c.robot_id = std::string(40, 'x');
  EXPECT_THROW(to_idl(c), std::invalid_argument);
}

// A free domain reserved for this test process while it runs (orchestrate/domain.hpp): parallel tests never share it.
int free_domain() {
  static const int d = static_cast<int>(orchestrate::choose_and_reserve_domain(getpid(), {}));
  return d;
}

// softloop-run's busy-domain check: a discovery probe sees any participant on the domain, a UDP-only one too.
TEST(DomainProbe, SeesAUdpOnlyParticipantAndNothingOnAFreeDomain) {
  const int d = free_domain();
  EXPECT_FALSE(participants_on_domain(static_cast<unsigned>(d), std::chrono::milliseconds(500)));
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  auto* other = factory->create_participant(d, default_participant_qos());  // UDPv4 only: no /dev/shm port files
  ASSERT_NE(other, nullptr);
  EXPECT_TRUE(participants_on_domain(static_cast<unsigned>(d), std::chrono::milliseconds(2000)));
  factory->delete_participant(other);
}

TEST(DdsProfiles, XmlProfilesLoadAndAgreeWithTheQosInCode) {
  load_profiles(std::string(SOFTLOOP_SOURCE_DIR) + "/deploy/dds/softloop-profiles.xml");
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos pq;
  ASSERT_EQ(factory->get_participant_qos_from_profile("softloop.participant", pq), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  EXPECT_FALSE(pq.transport().use_builtin_transports);
  ASSERT_EQ(pq.transport().user_transports.size(), 1u);
  const auto* udp = dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(
      pq.transport().user_transports.front().get());
  ASSERT_NE(udp, nullptr);
  EXPECT_EQ(udp->receiveBufferSize, udp_transport()->receiveBufferSize);
  EXPECT_EQ(udp->sendBufferSize, udp_transport()->sendBufferSize);
  EXPECT_EQ(pq.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod,
            default_participant_qos().wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod);
  auto* participant = factory->create_participant(free_domain(), fdds::PARTICIPANT_QOS_DEFAULT);
  ASSERT_NE(participant, nullptr);
  auto* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  auto* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  for (std::size_t i = 0; i < cosim::kTopicCount; ++i) {
    const auto topic = static_cast<cosim::Topic>(i);
    fdds::DataWriterQos w;
    ASSERT_EQ(publisher->get_datawriter_qos_from_profile(writer_profile(topic), w), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
        << writer_profile(topic);
    const fdds::DataWriterQos wc = default_writer_qos(topic);
    EXPECT_EQ(w.history().depth, wc.history().depth) << writer_profile(topic);
    EXPECT_EQ(w.history().kind, wc.history().kind);
    EXPECT_EQ(w.reliability().kind, wc.reliability().kind);
    EXPECT_EQ(w.durability().kind, wc.durability().kind);
    EXPECT_EQ(w.data_sharing().kind(), wc.data_sharing().kind());
    EXPECT_EQ(w.reliable_writer_qos().times.heartbeatPeriod, wc.reliable_writer_qos().times.heartbeatPeriod)
        << writer_profile(topic);
    EXPECT_EQ(w.publish_mode().kind, wc.publish_mode().kind);
    EXPECT_EQ(w.liveliness().kind, wc.liveliness().kind) << writer_profile(topic);
    EXPECT_EQ(w.liveliness().lease_duration, wc.liveliness().lease_duration) << writer_profile(topic);
    EXPECT_EQ(w.liveliness().announcement_period, wc.liveliness().announcement_period) << writer_profile(topic);
    fdds::DataReaderQos r;
    ASSERT_EQ(subscriber->get_datareader_qos_from_profile(reader_profile(topic), r), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
        << reader_profile(topic);
    const fdds::DataReaderQos rc = default_reader_qos(topic);
    EXPECT_EQ(r.history().depth, rc.history().depth) << reader_profile(topic);
    EXPECT_EQ(r.durability().kind, rc.durability().kind);
    EXPECT_EQ(r.reliability().kind, rc.reliability().kind);
    EXPECT_EQ(r.liveliness().kind, rc.liveliness().kind) << reader_profile(topic);
    EXPECT_EQ(r.liveliness().lease_duration, rc.liveliness().lease_duration) << reader_profile(topic);
  }
  participant->delete_contained_entities();
  factory->delete_participant(participant);
}

TEST(DdsProfiles, AMissingProfilesFileIsAClearError) {
  try {
    load_profiles("/nonexistent/profiles.xml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/profiles.xml"), std::string::npos) << e.what();
  }
}

// The lockstep run of tests/unit/cosim over a given transport factory; returns the states.
template <class Connect>
std::vector<cosim::RobotState> lockstep_run(Connect connect, std::string robot) {
  std::vector<cosim::RobotState> states;
  cosim::MasterOptions mo;
  mo.robot_id = robot;
  mo.participants = {"sensor", "controller"};
  mo.duration_ns = 300'000'000;
  mo.timeout = 10s;
  mo.on_state = [&](const cosim::RobotState& s) { states.push_back(s); };
  cosim::RunResult rs, rc, rm;
  std::thread sensor([&] {
    cosim::ParticipantOptions o;
    o.robot_id = robot;
    o.name = "sensor";
    o.stage = 1;
    o.inputs = {cosim::DataTopic::robot_state};
    o.outputs = {cosim::DataTopic::pose_measurement};
    o.timeout = 10s;
    cosim::LockstepParticipant p(connect("sensor"), o);
    rs = p.run(
        [](const cosim::StepInputs& in, cosim::StepOutputs& out) {
          for (const auto& s : in.robot_states) {
            cosim::PoseMeasurement m;
            m.seq = s.seq;
            m.sample_time_ns = m.delivery_time_ns = s.sim_time_ns;
            m.position = s.tip_position;
            out.publish(m);
          }
        },
        nullptr);
  });
  std::thread controller([&] {
    cosim::ParticipantOptions o;
    o.robot_id = robot;
    o.name = "controller";
    o.stage = 2;
    o.inputs = {cosim::DataTopic::pose_measurement};
    o.outputs = {cosim::DataTopic::tendon_command};
    o.timeout = 10s;
    cosim::LockstepParticipant p(connect("controller"), o);
    rc = p.run(
        [](const cosim::StepInputs& in, cosim::StepOutputs& out) {
          if (in.poses.empty()) return;
          const auto& x = in.poses.back().position;
          cosim::TendonCommand c;
          c.tension = {1.0 + 0.5 * (1.0 - x[0]), 0.5, 2.0 - x[1]};
          out.publish(std::move(c));
        },
        nullptr);
  });
  {
    cosim::testing::LagPlant plant;
    cosim::ClockMaster master(connect("physics"), mo);
    rm = master.run(plant, nullptr);
  }
  sensor.join();
  controller.join();
  EXPECT_EQ(rm.outcome, cosim::RunOutcome::finished) << rm.message;
  EXPECT_EQ(rs.outcome, cosim::RunOutcome::finished) << rs.message;
  EXPECT_EQ(rc.outcome, cosim::RunOutcome::finished) << rc.message;
  return states;
}

TEST(DdsLockstep, SameStatesOverDdsAsOverTheInMemoryBus) {
  cosim::InMemoryBus bus;
  const auto reference = lockstep_run([&](const std::string& n) { return bus.connect(n); }, "mem");
  DomainOptions d;
  d.domain_id = free_domain();
  const auto over_dds = lockstep_run([&](const std::string&) { return make_transport(d); },
                                     "dds" + std::to_string(getpid()));
  ASSERT_EQ(reference.size(), 30u);
  ASSERT_EQ(over_dds.size(), reference.size());
  for (std::size_t i = 0; i < reference.size(); ++i) {
    EXPECT_EQ(over_dds[i].sim_time_ns, reference[i].sim_time_ns);
    EXPECT_EQ(over_dds[i].tip_position, reference[i].tip_position) << "state " << i;
    EXPECT_EQ(over_dds[i].tension, reference[i].tension) << "state " << i;
  }
}

// unsubscribe() deletes the reader: what is published after it is not delivered, and a second call does nothing.
TEST(DdsTransport, NothingIsDeliveredAfterUnsubscribe) {
  DomainOptions d;
  d.domain_id = free_domain();
  auto writer = make_transport(d), reader = make_transport(d);
  writer->advertise(cosim::Topic::step_ack);
  std::mutex m;
  std::condition_variable cv;
  std::vector<std::uint64_t> got;
  reader->subscribe(cosim::Topic::step_ack, [&](cosim::Message&& msg) {
    std::lock_guard lock(m);
    got.push_back(std::get<cosim::StepAck>(msg).step);
    cv.notify_all();
  });
  cosim::StepAck ack;
  ack.robot_id = "unsub";
  ack.participant = "sensing";
  ack.step = 1;
  // until matched: the writer republishes step 1 (TRANSIENT_LOCAL, KEEP_LAST per instance)
  {
    std::unique_lock lock(m);
    for (int i = 0; i < 100 && got.empty(); ++i) {
      lock.unlock();
      writer->publish(cosim::Message(ack));
      lock.lock();
      cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return !got.empty(); });
    }
    ASSERT_FALSE(got.empty()) << "the reader never matched";
  }
  reader->unsubscribe(cosim::Topic::step_ack);
  const std::size_t before = got.size();
  ack.step = 2;
  writer->publish(cosim::Message(ack));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  {
    std::lock_guard lock(m);
    EXPECT_EQ(got.size(), before);
    for (std::uint64_t step : got) EXPECT_EQ(step, 1u);
  }
  reader->unsubscribe(cosim::Topic::step_ack);
  reader->close();
  writer->close();
}

TEST(DdsTransport, RejectsADomainOutOfRange) {
  DomainOptions d;
  d.domain_id = 233;
  try {
    make_transport(d);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--domain = 233"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace softloop::dds
