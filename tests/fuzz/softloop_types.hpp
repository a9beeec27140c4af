#pragma once
// The type descriptions of softloop's eight topic types, as a recorder learns them from discovery: built from
// the generated TypeObjects (introspect::describe), in cosim::Topic order.

#include <array>
#include <string>

#include <fastrtps/types/TypeObjectFactory.h>

#include "introspect/type_description.hpp"

// From the generated <dds/softloopTypeObject.h>, which is not included: it says `using namespace
// eprosima::fastrtps::types`, whose operator== templates make Protobuf's headers ambiguous.
void registersoftloopTypes();

namespace softloop::fuzz {

inline const std::array<introspect::TypeDescription, 8>& softloop_types() {
  static const std::array<introspect::TypeDescription, 8> types = [] {
    registersoftloopTypes();
    auto* f = eprosima::fastrtps::types::TypeObjectFactory::get_instance();
    std::array<introspect::TypeDescription, 8> out;
    const char* names[] = {"RobotState", "PoseMeasurement", "TendonCommand", "Setpoint",
                           "ModelUpdate", "Clock", "StepAck", "Status"};
    for (std::size_t i = 0; i < out.size(); ++i) {
      const std::string name = std::string("softloop::msg::") + names[i];
      const auto* id = f->get_type_identifier_trying_complete(name);
      out[i] = introspect::describe(f->build_dynamic_type(name, id, f->get_type_object(id)));
    }
    return out;
  }();
  return types;
}

}  // namespace softloop::fuzz
