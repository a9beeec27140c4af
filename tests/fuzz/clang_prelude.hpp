// Included before every file of the clang fuzz build (deploy/fuzz.sh: -include). In C++20, clang finds Fast DDS's
// `operator==(T, const ReturnCode_t&)` templates (fastrtps/types/TypesBase.h, brought into the global namespace
// by the generated TypeObject header's using-directive) as reversed candidates for comparisons inside Fast CDR's
// and fmt's inline functions, and rejects them as ambiguous; GCC accepts them. Parsing these headers first keeps
// the templates out of their lookup.
#pragma once
#include <fastcdr/Cdr.h>
#include <fmt/core.h>
#include <fmt/format.h>
