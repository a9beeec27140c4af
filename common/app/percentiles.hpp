#pragma once
// Nearest-rank percentiles of a sample (latencies, periods): the value at rank ceil(p n) of the sorted values
// (1-based). Used by softloop-topic delay, softloop-ping and the physics' loop latency.

#include <cstddef>
#include <vector>

namespace softloop::app {

struct Percentiles {
  std::size_t count = 0;
  double p50 = 0.0, p90 = 0.0, p99 = 0.0, max = 0.0;  // in the unit of the input; all 0 when count = 0
};

Percentiles percentiles(std::vector<double> values);

}  // namespace softloop::app
