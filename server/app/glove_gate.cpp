// Which glove datagrams are authentic (glove_gate.hpp).
#include "app/glove_gate.hpp"

namespace g2u::app {

GloveGate::GloveGate(const GlovePairing& pairing)
    : auth_(std::make_unique<GloveAuthenticator>(pairing.key)),
      paired_id_(pairing.glove_id),
      window_(pairing.resume) {}

RejectReason GloveGate::refuse(RejectReason r, const std::string& from, TimeUs now_us) {
  ++refused_;
  last_refused_us_ = now_us;
  kinds_ |= r == RejectReason::unauthenticated ? 1u : r == RejectReason::bad_mac ? 2u : 4u;
  if (first_from_.empty()) first_from_ = from;
  return r;
}

RejectReason GloveGate::check_tag(std::string_view datagram, const std::string& from, TimeUs now_us) {
  if (!auth_) return RejectReason::none;
  const RejectReason r = auth_->verify(datagram);
  return r == RejectReason::none ? r : refuse(r, from, now_us);
}

RejectReason GloveGate::check_order(const GloveFrame& frame, const std::string& from, TimeUs now_us) {
  if (!auth_) return RejectReason::none;
  if (!frame.has_boot) return refuse(RejectReason::unauthenticated, from, now_us);
  const RejectReason r = window_.admit(frame.boot, frame.seq);
  return r == RejectReason::none ? r : refuse(r, from, now_us);
}

std::string GloveGate::alarm_message() const {
  std::string kinds;
  const auto add = [&](unsigned bit, const char* what) {
    if ((kinds_ & bit) == 0) return;
    if (!kinds.empty()) kinds += ", ";
    kinds += what;
  };
  add(1u, "without an authentication tag");
  add(2u, "with a forged or corrupted tag");
  add(4u, "replayed or old");
  return "glove frames refused (" + kinds + "), the first from " + first_from_ +
         ": they do not fly; the paired glove is " + paired_id_;
}

bool GloveGate::on_tick(TimeUs now_us) {
  if (!last_refused_us_ || now_us - *last_refused_us_ < kAlarmForgetUs) return false;
  last_refused_us_.reset();
  kinds_ = 0;
  first_from_.clear();
  return true;
}

}  // namespace g2u::app
