// Encoder, streaming Parser and typed decode for MAVLink v2 (see codec.hpp for the contracts).
#include "uav/mavlink/codec.hpp"

#include <algorithm>
#include <cstring>

#include "uav/mavlink/crc.hpp"

namespace g2u::mavlink {

namespace {

template <class M>
constexpr MessageInfo info_of() {
  return {M::kId, M::kCrcExtra, static_cast<std::uint8_t>(M::kMinLen), static_cast<std::uint8_t>(M::kMaxLen),
          M::kName};
}

template <class... M>
constexpr std::array<MessageInfo, sizeof...(M)> table_of(std::variant<M...>*) {
  std::array<MessageInfo, sizeof...(M)> t{info_of<M>()...};
  std::sort(t.begin(), t.end(), [](const MessageInfo& a, const MessageInfo& b) { return a.id < b.id; });
  return t;
}

constexpr auto kTable = table_of(static_cast<Message*>(nullptr));

template <class M>
std::optional<Message> decode_one(const Frame& f) {
  return Message{M::decode(std::span<const std::uint8_t, M::kMaxLen>(f.payload.data(), M::kMaxLen))};
}

template <class... M>
std::optional<Message> decode_variant(const Frame& f, std::variant<M...>*) {
  std::optional<Message> out;
  ((f.msgid == M::kId ? (out = decode_one<M>(f), true) : false) || ...);
  return out;
}

std::uint16_t crc_at(const std::uint8_t* frame, std::size_t len, std::uint8_t crc_extra) {
  return frame_crc(std::span<const std::uint8_t>(frame, kHeaderLen + len), crc_extra);
}

}  // namespace

std::uint16_t frame_crc(std::span<const std::uint8_t> frame_to_payload_end, std::uint8_t crc_extra) {
  // Bytes 1 .. 9 + len: the header after the magic, then the payload.
  const std::uint16_t c = crc_accumulate(frame_to_payload_end.subspan(1), kCrcInit);
  return crc_accumulate(crc_extra, c);
}

std::size_t wire_bytes_into(const Frame& f, std::span<std::uint8_t, kMaxFrameLen> out) {
  std::uint8_t* b = out.data();
  b[0] = kMagicV2;
  b[1] = f.len;
  b[2] = f.incompat_flags;
  b[3] = f.compat_flags;
  b[4] = f.seq;
  b[5] = f.sysid;
  b[6] = f.compid;
  b[7] = static_cast<std::uint8_t>(f.msgid & 0xFF);
  b[8] = static_cast<std::uint8_t>((f.msgid >> 8) & 0xFF);
  b[9] = static_cast<std::uint8_t>((f.msgid >> 16) & 0xFF);
  std::memcpy(b + kHeaderLen, f.payload.data(), f.len);
  b[kHeaderLen + f.len] = static_cast<std::uint8_t>(f.checksum & 0xFF);
  b[kHeaderLen + f.len + 1] = static_cast<std::uint8_t>(f.checksum >> 8);
  if (f.is_signed()) std::memcpy(b + kHeaderLen + f.len + kChecksumLen, f.signature.data(), kSignatureLen);
  return f.wire_size();
}

std::vector<std::uint8_t> wire_bytes(const Frame& f) {
  std::array<std::uint8_t, kMaxFrameLen> buf{};
  const std::size_t n = wire_bytes_into(f, buf);
  return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n)};
}

std::span<const MessageInfo> known_messages() { return kTable; }

const MessageInfo* find_message_info(std::uint32_t msgid) {
  const auto it = std::lower_bound(kTable.begin(), kTable.end(), msgid,
                                   [](const MessageInfo& m, std::uint32_t id) { return m.id < id; });
  return (it != kTable.end() && it->id == msgid) ? &*it : nullptr;
}

std::size_t Encoder::encode_payload_into(std::uint32_t msgid, std::uint8_t crc_extra,
                                         std::span<const std::uint8_t> payload,
                                         std::span<std::uint8_t, kMaxFrameLen> out) {
  std::size_t len = std::min(payload.size(), kMaxPayloadLen);
  while (len > 1 && payload[len - 1] == 0) --len;  // MAVLink 2 truncation; byte 0 always stays
  std::uint8_t* f = out.data();
  f[0] = kMagicV2;
  f[1] = static_cast<std::uint8_t>(len);
  f[2] = 0;  // incompat: unsigned
  f[3] = 0;  // compat
  f[4] = seq_++;
  f[5] = sysid_;
  f[6] = compid_;
  f[7] = static_cast<std::uint8_t>(msgid & 0xFF);
  f[8] = static_cast<std::uint8_t>((msgid >> 8) & 0xFF);
  f[9] = static_cast<std::uint8_t>((msgid >> 16) & 0xFF);
  if (len > 0) std::memcpy(f + kHeaderLen, payload.data(), len);
  const std::uint16_t crc = crc_at(f, len, crc_extra);
  f[kHeaderLen + len] = static_cast<std::uint8_t>(crc & 0xFF);
  f[kHeaderLen + len + 1] = static_cast<std::uint8_t>(crc >> 8);
  return kHeaderLen + len + kChecksumLen;
}

void Parser::push(std::span<const std::uint8_t> bytes) {
  if (pos_ > 0) {  // keep only the unconsumed tail (at most one partial frame)
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos_));
    pos_ = 0;
  }
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
  counters_.bytes_in += bytes.size();
}

bool Parser::next(Frame& out) { return next_impl(out, false); }
bool Parser::next_final(Frame& out) { return next_impl(out, true); }

bool Parser::next_impl(Frame& out, bool final_chunk) {
  while (pos_ < buf_.size()) {
    const std::size_t avail = buf_.size() - pos_;
    const std::uint8_t magic = buf_[pos_];
    Step step;
    if (magic == kMagicV2) {
      step = try_v2(out, avail);
    } else if (magic == kMagicV1) {
      step = try_v1(avail);
    } else {  // skip to the next possible start byte in one go
      const auto from = buf_.begin() + static_cast<std::ptrdiff_t>(pos_);
      const auto it =
          std::find_if(from, buf_.end(), [](std::uint8_t b) { return b == kMagicV2 || b == kMagicV1; });
      const auto skipped = static_cast<std::size_t>(it - from);
      counters_.garbage_bytes += skipped;
      pos_ += skipped;
      continue;
    }
    if (step == Step::frame) return true;
    if (step == Step::need_more) {
      if (!final_chunk) return false;
      ++counters_.truncated;
      reject();
    }
  }
  return false;
}

Parser::Step Parser::reject() {
  ++counters_.garbage_bytes;
  ++pos_;
  return Step::rejected;
}

Parser::Step Parser::try_v2(Frame& out, std::size_t avail) {
  if (avail < kHeaderLen) return Step::need_more;
  const std::uint8_t* h = buf_.data() + pos_;
  const std::uint8_t len = h[1];
  const std::uint8_t incompat = h[2];
  if ((incompat & ~kIncompatSigned) != 0) {
    ++counters_.bad_incompat;
    return reject();
  }
  const std::uint32_t msgid = static_cast<std::uint32_t>(h[7]) | (static_cast<std::uint32_t>(h[8]) << 8) |
                              (static_cast<std::uint32_t>(h[9]) << 16);
  const MessageInfo* info = find_message_info(msgid);
  if (info == nullptr) {
    ++counters_.unknown_msgid;
    return reject();
  }
  const bool is_signed = (incompat & kIncompatSigned) != 0;
  const std::size_t total = kHeaderLen + len + kChecksumLen + (is_signed ? kSignatureLen : 0);
  if (avail < total) return Step::need_more;
  const std::uint16_t wire_crc =
      static_cast<std::uint16_t>(h[kHeaderLen + len] | (h[kHeaderLen + len + 1] << 8));
  if (crc_at(h, len, info->crc_extra) != wire_crc) {
    ++counters_.bad_crc;
    return reject();
  }
  out.len = len;
  out.incompat_flags = incompat;
  out.compat_flags = h[3];
  out.seq = h[4];
  out.sysid = h[5];
  out.compid = h[6];
  out.msgid = msgid;
  std::memcpy(out.payload.data(), h + kHeaderLen, len);
  std::fill(out.payload.begin() + len, out.payload.end(), std::uint8_t{0});
  out.checksum = wire_crc;
  out.signature.fill(0);
  if (is_signed) std::memcpy(out.signature.data(), h + kHeaderLen + len + kChecksumLen, kSignatureLen);
  pos_ += total;
  ++counters_.frames_ok;
  counters_.frame_bytes += total;
  track_seq(out);
  return Step::frame;
}

Parser::Step Parser::try_v1(std::size_t avail) {
  // v1: 0xFE len seq sysid compid msgid(1) payload crc(2); checked, then skipped whole.
  constexpr std::size_t kV1Header = 6;
  if (avail < kV1Header) return Step::need_more;
  const std::uint8_t* h = buf_.data() + pos_;
  const std::uint8_t len = h[1];
  const MessageInfo* info = find_message_info(h[5]);
  if (info == nullptr) return reject();
  const std::size_t total = kV1Header + len + kChecksumLen;
  if (avail < total) return Step::need_more;
  std::uint16_t crc = crc_accumulate(std::span<const std::uint8_t>(h + 1, kV1Header - 1 + len), kCrcInit);
  crc = crc_accumulate(info->crc_extra, crc);
  const std::uint16_t wire_crc =
      static_cast<std::uint16_t>(h[kV1Header + len] | (h[kV1Header + len + 1] << 8));
  if (crc != wire_crc) return reject();
  pos_ += total;
  ++counters_.v1_skipped;
  counters_.frame_bytes += total;
  return Step::rejected;
}

void Parser::track_seq(const Frame& f) {
  LinkSeqStats& s = links_[static_cast<std::uint16_t>((f.sysid << 8) | f.compid)];
  if (s.received > 0) s.lost += static_cast<std::uint8_t>(f.seq - s.last_seq - 1);
  ++s.received;
  s.last_seq = f.seq;
}

std::vector<Frame> Parser::feed(std::span<const std::uint8_t> bytes) {
  push(bytes);
  std::vector<Frame> frames;
  Frame f;
  while (next(f)) frames.push_back(f);
  return frames;
}

std::vector<Frame> Parser::feed_datagram(std::span<const std::uint8_t> bytes) {
  push(bytes);
  std::vector<Frame> frames;
  Frame f;
  while (next_final(f)) frames.push_back(f);
  return frames;
}

LinkSeqStats Parser::link_stats(std::uint8_t sysid, std::uint8_t compid) const {
  const auto it = links_.find(static_cast<std::uint16_t>((sysid << 8) | compid));
  return it == links_.end() ? LinkSeqStats{} : it->second;
}

void Parser::reset() {
  buf_.clear();
  pos_ = 0;
  counters_ = {};
  links_.clear();
}

std::optional<Message> decode(const Frame& f) { return decode_variant(f, static_cast<Message*>(nullptr)); }

}  // namespace g2u::mavlink
