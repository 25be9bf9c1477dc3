// MAVLink v2 framing: the message table, an Encoder (frames with sequence numbers and CRC) and a
// streaming Parser (resynchronising, counting every rejected byte), plus typed decoding.
//
// Pure and standard-library only: no sockets, clock or logging. See docs/mavlink.md.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <variant>
#include <vector>

#include "uav/mavlink/messages.hpp"

namespace g2u::mavlink {

inline constexpr std::uint8_t kMagicV2 = 0xFD;
inline constexpr std::uint8_t kMagicV1 = 0xFE;
inline constexpr std::size_t kHeaderLen = 10;  ///< magic .. msgid (v2)
inline constexpr std::size_t kChecksumLen = 2;
inline constexpr std::size_t kSignatureLen = 13;  ///< link_id, 6-byte timestamp, 6-byte signature
inline constexpr std::size_t kMaxPayloadLen = 255;
inline constexpr std::size_t kMaxFrameLen = kHeaderLen + kMaxPayloadLen + kChecksumLen + kSignatureLen;
inline constexpr std::uint8_t kIncompatSigned = 0x01;  ///< the only incompat flag defined

/// Wire facts of one message we know (the parser needs crc_extra to check a frame).
struct MessageInfo {
  std::uint32_t id = 0;
  std::uint8_t crc_extra = 0;
  std::uint8_t min_len = 0;  ///< base (v1) payload length
  std::uint8_t max_len = 0;  ///< with v2 extensions
  const char* name = "";
};

/// The messages of messages.hpp, ordered by id.
std::span<const MessageInfo> known_messages();
/// The entry for msgid, or nullptr when it is not one of ours.
const MessageInfo* find_message_info(std::uint32_t msgid);

/// One verified v2 frame.
struct Frame {
  std::uint8_t len = 0;             ///< payload length on the wire (after zero truncation), 0..255
  std::uint8_t incompat_flags = 0;  ///< 0, or kIncompatSigned
  std::uint8_t compat_flags = 0;    ///< passed through, unknown bits ignored
  std::uint8_t seq = 0;
  std::uint8_t sysid = 0;
  std::uint8_t compid = 0;
  std::uint32_t msgid = 0;                             ///< 24 bits
  std::array<std::uint8_t, kMaxPayloadLen> payload{};  ///< bytes [len, 255) are zero
  std::uint16_t checksum = 0;                          ///< as received (it matched)
  /// Present when is_signed(): link_id, timestamp (48-bit LE, 10 us since 2015-01-01), first 6
  /// bytes of the SHA-256 signature. Passed through as received: the parser does not verify it
  /// (that needs the key: uav/mavlink/signing.hpp, `Signing::check`).
  std::array<std::uint8_t, kSignatureLen> signature{};

  bool is_signed() const { return (incompat_flags & kIncompatSigned) != 0; }
  /// Bytes this frame occupied on the wire.
  std::size_t wire_size() const {
    return kHeaderLen + len + kChecksumLen + (is_signed() ? kSignatureLen : 0);
  }
};

/// The v2 checksum of frame (magic .. last payload byte, kHeaderLen + len bytes): X.25 over bytes
/// 1 .. 9 + len, then crc_extra.
std::uint16_t frame_crc(std::span<const std::uint8_t> frame_to_payload_end, std::uint8_t crc_extra);

/// Writes f as it was on the wire (header, payload, checksum, and the 13 signature bytes when it is
/// signed) into out; returns the size (f.wire_size()).
std::size_t wire_bytes_into(const Frame& f, std::span<std::uint8_t, kMaxFrameLen> out);
/// f as it was on the wire.
std::vector<std::uint8_t> wire_bytes(const Frame& f);

/// Builds complete unsigned v2 frames from one (sysid, compid) with an auto-incrementing seq
/// (Signing::sign turns one into a signed frame).
class Encoder {
 public:
  Encoder(std::uint8_t sysid, std::uint8_t compid) : sysid_(sysid), compid_(compid) {}

  /// A frame for msg; consumes one sequence number.
  template <class M>
  std::vector<std::uint8_t> encode(const M& msg) {
    std::array<std::uint8_t, kMaxFrameLen> buf{};
    const std::size_t n = encode_into(msg, buf);
    return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n)};
  }

  /// Writes the frame for msg into out (no allocation); returns its size. Consumes one seq.
  template <class M>
  std::size_t encode_into(const M& msg, std::span<std::uint8_t, kMaxFrameLen> out) {
    std::array<std::uint8_t, M::kMaxLen> payload{};
    msg.encode(payload);
    return encode_payload_into(M::kId, M::kCrcExtra, payload, out);
  }

  /// Frames an already-encoded payload: trailing zeros are truncated but the first byte is always
  /// kept (len >= 1); payload longer than 255 bytes is cut. Returns the frame size.
  std::size_t encode_payload_into(std::uint32_t msgid, std::uint8_t crc_extra,
                                  std::span<const std::uint8_t> payload,
                                  std::span<std::uint8_t, kMaxFrameLen> out);

  std::uint8_t next_seq() const { return seq_; }
  /// Sets the sequence number of the next frame (test vectors start at a given seq).
  void set_next_seq(std::uint8_t seq) { seq_ = seq; }
  std::uint8_t sysid() const { return sysid_; }
  std::uint8_t compid() const { return compid_; }

 private:
  std::uint8_t sysid_;
  std::uint8_t compid_;
  std::uint8_t seq_ = 0;
};

/// Everything the parser consumed, by fate. Invariant:
/// bytes_in == frame_bytes + garbage_bytes + pending_bytes().
struct ParserCounters {
  std::uint64_t bytes_in = 0;       ///< bytes pushed
  std::uint64_t frames_ok = 0;      ///< verified v2 frames yielded
  std::uint64_t frame_bytes = 0;    ///< bytes of yielded frames and of skipped v1 frames
  std::uint64_t bad_crc = 0;        ///< v2 candidates of a known msgid whose CRC failed
  std::uint64_t unknown_msgid = 0;  ///< v2 candidates of a msgid we cannot check (no CRC_EXTRA)
  std::uint64_t bad_incompat = 0;   ///< v2 candidates with incompat bits other than 0x01
  std::uint64_t v1_skipped = 0;     ///< CRC-valid v1 frames of known messages, skipped (not yielded)
  std::uint64_t truncated = 0;      ///< candidates cut short by the end of a datagram
  std::uint64_t garbage_bytes = 0;  ///< bytes consumed outside any accepted frame (one per
                                    ///< rejected candidate's magic byte, plus the scan between)
};

/// Sequence statistics of one (sysid, compid) sender, for link health.
struct LinkSeqStats {
  std::uint64_t received = 0;  ///< frames accepted
  std::uint64_t lost = 0;      ///< sum of forward gaps in seq (mod 256); a duplicate counts 255
  std::uint8_t last_seq = 0;
};

/// Streaming MAVLink v2 parser. Feed it bytes in any chunking; it yields each verified frame once.
///
/// Behaviour: scans for 0xFD; a candidate with unknown incompat bits, an unknown msgid or a bad
/// CRC is dropped and counted, and scanning resumes at the byte after its 0xFD (not after its
/// claimed length, so a real frame inside or just after garbage is found). Signed frames (incompat
/// 0x01) are accepted and their 13 signature bytes exposed, unverified (Signing::check verifies). v1 frames
/// (0xFE) of known messages with a valid CRC are skipped whole and counted; other 0xFE bytes are garbage.
/// Payloads longer than a message's max length (newer extensions) are accepted; len 0 is accepted.
class Parser {
 public:
  /// Appends bytes to the internal buffer (at most one partial frame is kept between calls).
  void push(std::span<const std::uint8_t> bytes);
  /// Produces the next verified frame from pushed bytes; false when more bytes are needed.
  bool next(Frame& out);
  /// As next(), but treats the buffer as complete (end of a datagram): a candidate that would need
  /// more bytes is dropped (counted as truncated), so nothing stays pending once it returns false.
  bool next_final(Frame& out);

  /// push() then every frame next() yields (stream transports: serial, TCP).
  std::vector<Frame> feed(std::span<const std::uint8_t> bytes);
  /// push() then every frame next_final() yields (datagram transports: one UDP datagram).
  std::vector<Frame> feed_datagram(std::span<const std::uint8_t> bytes);

  const ParserCounters& counters() const { return counters_; }
  std::size_t pending_bytes() const { return buf_.size() - pos_; }
  /// Sequence statistics per sender, keyed by (sysid << 8 | compid).
  const std::map<std::uint16_t, LinkSeqStats>& links() const { return links_; }
  LinkSeqStats link_stats(std::uint8_t sysid, std::uint8_t compid) const;
  /// Forgets pending bytes, counters and sequence statistics.
  void reset();

 private:
  enum class Step { need_more, rejected, frame };
  bool next_impl(Frame& out, bool final_chunk);
  Step try_v2(Frame& out, std::size_t avail);
  Step try_v1(std::size_t avail);
  Step reject();
  void track_seq(const Frame& f);

  std::vector<std::uint8_t> buf_;
  std::size_t pos_ = 0;  ///< first unconsumed byte of buf_
  ParserCounters counters_;
  std::map<std::uint16_t, LinkSeqStats> links_;
};

/// Every message type of messages.hpp.
using Message = std::variant<Heartbeat, SysStatus, GpsRawInt, Attitude, LocalPositionNed, GlobalPositionInt,
                             ManualControl, VfrHud, CommandLong, CommandAck, SetPositionTargetLocalNed,
                             PositionTargetLocalNed, BatteryStatus, EkfStatusReport, HomePosition,
                             ExtendedSysState, Statustext>;

/// The typed message in f, or nullopt when f.msgid is not one of ours.
std::optional<Message> decode(const Frame& f);

/// f's payload as M, or nullopt when f carries another message.
template <class M>
std::optional<M> decode_as(const Frame& f) {
  if (f.msgid != M::kId) return std::nullopt;
  return M::decode(std::span<const std::uint8_t, M::kMaxLen>(f.payload.data(), M::kMaxLen));
}

}  // namespace g2u::mavlink
