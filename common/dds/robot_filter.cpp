#include "dds/robot_filter.hpp"

#include <cstring>
#include <string>

namespace softloop::dds {

std::string robot_partition(std::string_view robot_id) { return "softloop.robot." + std::string(robot_id); }

namespace {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

class RobotFilter final : public fdds::IContentFilter {
 public:
  explicit RobotFilter(std::string robot) : robot_(std::move(robot)) {}
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const override {
    const auto id = robot_id_of(payload.data, payload.length);
    return id && *id == robot_;
  }

 private:
  std::string robot_;
};

}  // namespace

std::optional<std::string_view> robot_id_of(const std::uint8_t* data, std::size_t size) {
  // [0, 0 | 1, options (2)] [length: uint32] [characters, NUL]: the string starts the body, so it is aligned
  if (data == nullptr || size < 8 || data[0] != 0 || (data[1] != 0 && data[1] != 1)) return std::nullopt;
  const bool little = data[1] == 1;
  std::uint32_t length = 0;
  for (int i = 0; i < 4; ++i) {
    length |= static_cast<std::uint32_t>(data[4 + (little ? i : 3 - i)]) << (8 * i);
  }
  if (length == 0 || length > size - 8 || data[8 + length - 1] != 0) return std::nullopt;
  return std::string_view(reinterpret_cast<const char*>(data + 8), length - 1);
}

ReturnCode_t RobotFilterFactory::create_content_filter(const char* filter_class_name, const char*,
                                                       const fdds::TopicDataType*, const char* filter_expression,
                                                       const ParameterSeq& filter_parameters,
                                                       fdds::IContentFilter*& filter_instance) {
  if (filter_class_name == nullptr || std::strcmp(filter_class_name, kRobotFilterClass) != 0) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  // Fast DDS passes a null expression when only the parameters change: keep the expression, take the new robot
  if (filter_expression != nullptr && std::strcmp(filter_expression, kRobotFilterExpression) != 0) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  if (filter_parameters.length() != 1 || filter_parameters[0] == nullptr) return ReturnCode_t::RETCODE_BAD_PARAMETER;
  const std::string quoted = filter_parameters[0];
  if (quoted.size() < 3 || quoted.size() > 33 || quoted.front() != '\'' || quoted.back() != '\'' ||
      quoted.find('\'', 1) != quoted.size() - 1) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  delete_content_filter(filter_class_name, filter_instance);
  filter_instance = new RobotFilter(quoted.substr(1, quoted.size() - 2));
  return ReturnCode_t::RETCODE_OK;
}

ReturnCode_t RobotFilterFactory::delete_content_filter(const char*, fdds::IContentFilter* filter_instance) {
  delete static_cast<RobotFilter*>(filter_instance);
  return ReturnCode_t::RETCODE_OK;
}

RobotFilterFactory& RobotFilterFactory::instance() {
  static RobotFilterFactory factory;
  return factory;
}

}  // namespace softloop::dds
