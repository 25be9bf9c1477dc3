// Debounced push button (see button.hpp).
#include "g2u_fw/button.hpp"

namespace g2u::fw {

bool Debouncer::update(bool raw_pressed, std::uint64_t now_us) {
  if (!state_.started) {
    // Boot: the first level is taken as the state only once it has held, like any other change.
    state_.started = true;
    state_.candidate = raw_pressed;
    state_.since_us = now_us;
  }
  if (raw_pressed != state_.candidate) {
    state_.candidate = raw_pressed;
    state_.since_us = now_us;
  }
  if (state_.candidate != state_.stable && now_us - state_.since_us >= params_.debounce_us) {
    state_.stable = state_.candidate;
  }
  return state_.stable;
}

}  // namespace g2u::fw
