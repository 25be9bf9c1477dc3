// Options of the session recorder (queue, batching, retention); part of the console config.
#pragma once

#include <cstddef>
#include <cstdint>

namespace g2u::storage {

struct RecorderOptions {
  /// Records the queue holds before new ones are dropped (and counted). Default 65536
  /// (about 30 s of a 1 kHz glove with estimates and commands).
  std::size_t queue_capacity = 65536;
  /// The writer commits when this many records are waiting, or every flush_interval_ms. Default 2000.
  int batch_max_rows = 2000;
  /// Longest time between commits, ms: what a crash can lose. Default 200.
  int flush_interval_ms = 200;
  /// Retention by size: oldest finished sessions are deleted while the database holds more
  /// than this, bytes. 0 = off (default).
  std::int64_t retention_max_bytes = 0;
  /// Retention by age: finished sessions started more than this many days ago are deleted.
  /// 0 = off (default).
  int retention_max_age_days = 0;
};

}  // namespace g2u::storage
