#pragma once
// Whether Fast DDS 2.9 can read CDR bytes (with their 4-byte encapsulation header) as a sample of a type, decided
// without Fast DDS. Its DynamicData::deserialize throws when the bytes run out, or when a boolean is neither 0
// nor 1, and a sequence or array element it was reading at that moment is leaked: created by DynamicDataFactory,
// never handed to its parent, still registered with the factory (so LeakSanitizer never reports it). Every
// truncated sample of a type with sequences or arrays cost softloop-topic and softloop-record (recording and
// export) memory, and the factory's growing registry slowed every later decode. Bytes are handed to Fast DDS only
// once this check has passed.
//
// The walk mirrors Fast CDR 1.0.26 and Fast DDS 2.9.1 exactly (tests/unit/introspect/cdr_check_test.cpp compares
// them on truncated and mutated samples of every softloop type):
//   - header: byte 0 is 0, byte 1 is 0..3 (bit 0 the endianness; PL_CDR's bit is read as plain CDR), 2 option bytes;
//   - a primitive of n bytes is aligned to n from the start of the body (an enum: 4 bytes);
//   - a string is a uint32 length, then that many bytes (0: an empty string, no bytes);
//   - a sequence is a uint32 length, then its elements; an array its elements, every dimension multiplied out;
//   - a struct's members are read in the description's order (Fast DDS renumbers them so), but for one quirk: an
//     unnamed member is dropped and only the first (named members) positions are read.
// Bounds of strings and sequences are not checked, as Fast DDS 2.9 does not check them.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include <proto/introspect.pb.h>

namespace softloop::introspect {

// Nothing when Fast DDS reads the bytes to the end of the type; otherwise what stops it, e.g.
// "at byte 61, member roster[0].counts[3] (uint64): 8 bytes needed, 3 left". Trailing bytes are allowed.
std::optional<std::string> cdr_fault(const TypeDescription& type, const std::uint8_t* bytes, std::size_t size);

}  // namespace softloop::introspect
