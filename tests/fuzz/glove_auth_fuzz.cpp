// Fuzz target: authenticated glove frames (docs/protocol.md, "Authenticated frames") through the
// console's gate as the engine runs it: the tag (g2u::GloveAuthenticator), then the decoder, then the
// (boot, seq) anti-replay window (g2u::ReplayWindow), with a fixed key. The input is datagrams
// separated by NUL bytes.
//
// Checks: the tag check is deterministic and refuses only as unauthenticated or bad_mac; a datagram
// it accepts ends in the documented 42-byte tag member; any text ending in '}' signs to a datagram
// that verifies, and one changed byte of the signed part makes it bad_mac; a (boot, seq) the window
// accepted is refused the second time; the window's newest mark never goes back; the gate's refusal
// count equals the refusals it returned.
#include <algorithm>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>

#include "app/glove_gate.hpp"
#include "fuzz/fuzz_check.hpp"
#include "g2u/frame_decoder.hpp"
#include "g2u/glove_auth.hpp"

namespace {

using g2u::RejectReason;
using g2u::fuzz::check;

g2u::app::GlovePairing pairing() {
  g2u::app::GlovePairing p;
  p.glove_id = "G2U-SIM";
  for (std::size_t i = 0; i < p.key.size(); ++i) p.key[i] = static_cast<std::uint8_t>(i);
  return p;
}

bool mark_before(const g2u::ReplayMark& a, const g2u::ReplayMark& b) {
  return a.boot < b.boot || (a.boot == b.boot && a.seq < b.seq);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const g2u::app::GlovePairing kPairing = pairing();
  static const g2u::GloveAuthenticator kAuth(kPairing.key);
  g2u::app::GloveGate gate(kPairing);
  g2u::FrameDecoder decoder;
  g2u::GloveFrame frame;
  std::uint64_t refusals = 0;
  std::optional<g2u::ReplayMark> newest;
  const std::string_view input = g2u::fuzz::as_text(data, size);
  for (std::size_t start = 0; start <= input.size();) {
    const std::size_t end = std::min(input.find('\0', start), input.size());
    const std::string_view d = input.substr(start, end - start);
    start = end + 1;

    const RejectReason tag = gate.check_tag(d, "fuzz:1", 0);
    check(tag == kAuth.verify(d), "the tag check is not deterministic");
    check(tag == RejectReason::none || tag == RejectReason::unauthenticated || tag == RejectReason::bad_mac,
          "tag check refused as %s", g2u::to_string(tag));
    if (tag == RejectReason::none) {
      check(d.size() >= g2u::kGloveMacSuffixChars &&
                d.substr(d.size() - g2u::kGloveMacSuffixChars, 8) == ",\"mac\":\"" &&
                d.substr(d.size() - 2) == "\"}",
            "an accepted datagram without the tag member at its end");
    } else {
      ++refusals;
    }

    // Any text ending in '}' signs to a datagram that verifies; a changed byte breaks it.
    if (!d.empty() && d.back() == '}') {
      const std::uint32_t boot = static_cast<std::uint32_t>(d.size() * 2654435761u);
      std::string s = kAuth.sign(d, boot);
      check(kAuth.verify(s) == RejectReason::none, "a datagram the console signed does not verify");
      const std::size_t at = d.size() % (s.size() - g2u::kGloveMacSuffixChars);
      s[at] = static_cast<char>(s[at] ^ 0x20);
      check(kAuth.verify(s) == RejectReason::bad_mac, "a changed byte %zu still verifies", at);
    }

    if (tag != RejectReason::none || decoder.decode(d, frame) != RejectReason::none) continue;
    const RejectReason order = gate.check_order(frame, "fuzz:1", 0);
    check(order == RejectReason::none || order == RejectReason::unauthenticated ||
              order == RejectReason::replayed,
          "order check refused as %s", g2u::to_string(order));
    if (order != RejectReason::none) {
      ++refusals;
      continue;
    }
    const std::optional<g2u::ReplayMark> mark = gate.mark();
    check(mark.has_value(), "no mark after an accepted frame");
    check(!newest || !mark_before(*mark, *newest), "the newest mark went back");
    newest = mark;
    check(gate.check_order(frame, "fuzz:1", 0) == RejectReason::replayed, "a frame was accepted twice");
    ++refusals;
  }
  check(gate.refused() == refusals, "refused() %llu, refusals returned %llu",
        static_cast<unsigned long long>(gate.refused()), static_cast<unsigned long long>(refusals));
  return 0;
}
