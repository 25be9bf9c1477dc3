// STATUSTEXT reassembly (chunks of one id joined, gaps and timeouts marked).
#include "uav/mavlink/statustext.hpp"

#include <limits>

namespace g2u::mavlink {

void StatustextAssembler::add(const Statustext& m, TimeUs now_us, std::vector<AutopilotText>& out) {
  const std::string part = m.text_string();
  const bool last = part.size() < m.text.size();  // NUL-terminated: the text ends here
  if (m.id == 0) {
    flush(out);  // a new text while a chunked one is pending: that one is not coming back whole
    out.push_back({now_us, m.severity, part, false});
    trim(out.back().text);
    return;
  }
  if (pending_ && pending_->id != m.id) flush(out);
  if (!pending_) {
    pending_ = Pending{m.id, 0, {now_us, m.severity, "", false}};
    if (m.chunk_seq != 0) {
      pending_->text.text = "...";
      pending_->text.incomplete = true;
    }
  } else if (m.chunk_seq != pending_->next_seq) {
    if (m.chunk_seq < pending_->next_seq) return;  // a repeated chunk
    pending_->text.text += "...";
    pending_->text.incomplete = true;
  }
  pending_->text.text += part;
  pending_->text.now_us = now_us;
  pending_->next_seq = static_cast<std::uint8_t>(m.chunk_seq + 1);
  if (last) flush(out);
}

void StatustextAssembler::poll(TimeUs now_us, std::vector<AutopilotText>& out) {
  // A text of exactly 50 * n characters has no short last chunk: it ends by this timeout, whole
  // as far as we can tell (a lost last chunk looks the same).
  if (pending_ && now_us - pending_->text.now_us >= kChunkTimeoutUs) flush(out);
}

TimeUs StatustextAssembler::next_deadline_us() const {
  return pending_ ? pending_->text.now_us + kChunkTimeoutUs : std::numeric_limits<TimeUs>::max();
}

void StatustextAssembler::flush(std::vector<AutopilotText>& out) {
  if (!pending_) return;
  out.push_back(std::move(pending_->text));
  pending_.reset();
  trim(out.back().text);
}

void StatustextAssembler::trim(std::string& s) {
  // PX4 ends some texts with a tab or newline: not part of what the operator should read.
  while (!s.empty() && static_cast<unsigned char>(s.back()) <= ' ') s.pop_back();
}

}  // namespace g2u::mavlink
