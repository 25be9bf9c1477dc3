// Lossless codec of the recorded pipeline inputs: JSON glove datagrams are split into a template
// (the text between numbers, sent once per session) and their numbers (delta coded per slot);
// other payloads are XOR-coded against the previous one of their kind; each chunk is deflated.
// Decoding gives back every payload bit-identical, in the recorded order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "storage/storage_types.hpp"

namespace g2u::storage {

/// State shared by the encoder and the decoder: it lives for one whole session, so chunks must
/// be decoded in order from the session's first.
struct InputCodecState {
  struct Slot {
    std::int64_t value = 0;
    std::uint32_t shape = 0;
  };
  struct Template {
    std::vector<std::string> literals;  // numbers + 1 pieces of text around the numbers
    std::vector<Slot> slots;            // previous number per slot
  };
  std::vector<Template> templates;
  TimeUs prev_now_us = 0;
  std::string prev_payload[kInputKindCount];
};

/// Most templates a session keeps; further new shapes of datagram are stored raw.
inline constexpr std::size_t kMaxTemplates = 4096;

/// A number token of a datagram: "-?D+(.D+)?" with at most 18 digits in all.
struct NumberToken {
  std::uint64_t mantissa = 0;  ///< all digits, integer and fraction, as one integer
  std::uint32_t int_digits = 0;
  std::uint32_t frac_digits = 0;
  bool negative = false;
};

class InputEncoder {
 public:
  void add(InputKind kind, TimeUs now_us, std::string_view payload);
  std::size_t items() const { return items_; }
  std::size_t raw_bytes() const { return raw_.size(); }
  /// The deflated chunk of everything added since the last call (empty when nothing was added);
  /// raw_size receives the decoded size, needed by the decoder.
  std::string finish_chunk(std::size_t& raw_size);

 private:
  std::uint8_t add_datagram(std::string_view payload);  // returns the item mode
  InputCodecState st_;
  std::vector<std::string_view> literals_;  // scratch
  std::vector<NumberToken> numbers_;        // scratch
  std::unordered_map<std::string, std::size_t> template_ids_;
  std::string raw_;
  std::size_t items_ = 0;
};

class InputDecoder {
 public:
  /// Decodes one chunk (the next in session order) and appends its rows. Throws
  /// std::runtime_error on a malformed chunk.
  void decode_chunk(std::string_view chunk, std::size_t raw_size, std::vector<InputRow>& out);

 private:
  InputCodecState st_;
};

/// zlib raw deflate / inflate helpers (throw std::runtime_error on failure).
std::string deflate_bytes(std::string_view raw, int level);
std::string inflate_bytes(std::string_view z, std::size_t raw_size);

}  // namespace g2u::storage
