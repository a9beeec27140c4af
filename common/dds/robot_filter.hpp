#pragma once
// The content filter of a robot's readers (DomainOptions::robot_filter): a sample passes when its robot_id equals
// the reader's robot. robot_id is the first member of every softloop type (`@key string<32> robot_id`,
// idl/softloop.idl), so it is read straight from the serialized bytes — the 4-byte encapsulation header, then a
// uint32 length (the NUL included) in the header's byte order and the characters — instead of deserializing the
// sample, as Fast DDS's built-in SQL filter does (a DynamicData per sample and per reader: ~35 % of the lockstep's
// CPU time, `cosim_bench --no-robot-filter`).
//
// Registered on every softloop participant as the filter class kRobotFilterClass, so a softloop writer filters
// for its readers (writer-side filtering) and a foreign writer's samples are filtered by the reader.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <fastdds/dds/topic/IContentFilterFactory.hpp>

namespace softloop::dds {

inline constexpr const char* kRobotFilterClass = "SOFTLOOP_ROBOT_ID";
// The filter expression; its one parameter is the robot id in single quotes, as in DDS-SQL.
inline constexpr const char* kRobotFilterExpression = "robot_id = %0";

// The DDS partition of a robot's publisher and subscriber (DomainOptions::robot_filter): "softloop.robot.ID".
// Readers and writers of different robots then do not match at all; the content filter alone still matched every
// robot's readers with every robot's writers, each writer keeping a reliable session (heartbeats, GAPs for the
// samples it filters out) with every robot's readers: R² sessions, the publishing CPU of `traffic_bench` growing
// 2.7x from 5 to 10 robots. kEveryRobot, a wildcard, matches every robot's partition and itself:
// transports without a robot, softloop-topic, softloop-record and softloop-replay use it.
std::string robot_partition(std::string_view robot_id);
inline constexpr const char* kEveryRobot = "*";

// The robot_id of a serialized softloop sample (CDR or CDR_LE encapsulation); nullopt when the bytes cannot hold
// one (unknown encapsulation, a length past the end, no NUL where the length says).
std::optional<std::string_view> robot_id_of(const std::uint8_t* data, std::size_t size);

class RobotFilterFactory final : public eprosima::fastdds::dds::IContentFilterFactory {
 public:
  // Accepts kRobotFilterExpression with one parameter 'ID' (1 to 31 characters, no quote); anything else is
  // RETCODE_BAD_PARAMETER (Fast DDS then refuses the content-filtered topic).
  ReturnCode_t create_content_filter(const char* filter_class_name, const char* type_name,
                                     const eprosima::fastdds::dds::TopicDataType* data_type,
                                     const char* filter_expression, const ParameterSeq& filter_parameters,
                                     eprosima::fastdds::dds::IContentFilter*& filter_instance) override;
  ReturnCode_t delete_content_filter(const char* filter_class_name,
                                     eprosima::fastdds::dds::IContentFilter* filter_instance) override;

  // The process-wide instance every participant registers (Fast DDS keeps the pointer).
  static RobotFilterFactory& instance();
};

}  // namespace softloop::dds
