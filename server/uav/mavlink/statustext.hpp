// STATUSTEXT reassembly: the autopilot's own words, whole.
//
// A STATUSTEXT carries at most 50 characters. Longer texts are split (MAVLink 2 extension fields):
// every chunk of one text has the same non-zero `id` and `chunk_seq` 0, 1, 2...; the text ends with
// the first chunk shorter than 50 characters (NUL-terminated). `id` 0 is a text of one message.
// Pure and clock-free: time comes in as now_us.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "g2u/types.hpp"
#include "uav/mavlink/messages.hpp"

namespace g2u::mavlink {

/// One text from the autopilot, joined from its chunks.
struct AutopilotText {
  TimeUs now_us = 0;                      ///< when its last chunk arrived
  std::uint8_t severity = kSeverityInfo;  ///< MAV_SEVERITY (0 emergency .. 7 debug)
  std::string text;
  bool incomplete = false;  ///< a chunk is missing (a gap in chunk_seq): "..." marks the place
};

class StatustextAssembler {
 public:
  /// A chunked text whose last chunk has not come this long after its previous one is given out as
  /// it is.
  static constexpr TimeUs kChunkTimeoutUs = 1'000'000;

  /// Adds one STATUSTEXT; appends every text completed by it (usually 0 or 1) to `out`.
  void add(const Statustext& m, TimeUs now_us, std::vector<AutopilotText>& out);
  /// Gives out a pending chunked text that timed out.
  void poll(TimeUs now_us, std::vector<AutopilotText>& out);
  /// When poll() has work; INT64_MAX when nothing is pending.
  TimeUs next_deadline_us() const;

 private:
  void flush(std::vector<AutopilotText>& out);
  static void trim(std::string& s);

  struct Pending {
    std::uint16_t id = 0;
    std::uint8_t next_seq = 0;
    AutopilotText text;
  };
  std::optional<Pending> pending_;
};

}  // namespace g2u::mavlink
