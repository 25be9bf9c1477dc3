// The console's one clock, read at the edges (sockets, timers) and passed into the pipeline as now.
// Shared by the layers that read it (app, glove, uav): it depends on nothing but the value types.
#pragma once

#include <chrono>

#include "g2u/types.hpp"

namespace g2u {

/// Monotonic console time in microseconds (steady_clock; arbitrary epoch).
inline TimeUs monotonic_now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace g2u
