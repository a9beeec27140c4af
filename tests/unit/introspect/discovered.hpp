#pragma once
// The TypeDescription of a softloop type as a reader learns it from discovery: the TypeObject fastddsgen generates
// (the one a writer announces) -> DynamicType -> introspect::describe. For the introspection unit tests.
#include <string>

#include <fastrtps/types/TypeObjectFactory.h>

#include "introspect/type_description.hpp"

// From the generated <dds/softloopTypeObject.h>, which is not included: it says `using namespace
// eprosima::fastrtps::types`, whose operator== templates make Protobuf's headers ambiguous.
void registersoftloopTypes();

namespace softloop::test_support {

inline introspect::TypeDescription discovered(const std::string& name) {
  static const bool once = (registersoftloopTypes(), true);
  (void)once;
  auto* f = eprosima::fastrtps::types::TypeObjectFactory::get_instance();
  const auto* id = f->get_type_identifier_trying_complete(name);
  return introspect::describe(f->build_dynamic_type(name, id, f->get_type_object(id)));
}

}  // namespace softloop::test_support
