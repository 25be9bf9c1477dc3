// The operator's paired glove (docs/security.md, "Glove keys"): the glove id, its key and where its
// authenticated stream may resume. Part of the operator profile, kept in its own file,
// DATA_DIR/pairing-OPERATOR.json with mode 0600, because the session database, which holds the rest
// of the profile, is meant to be copied for review.
#pragma once

#include <optional>
#include <string>

#include "g2u/glove_auth.hpp"

namespace g2u::app {

struct GlovePairing {
  std::string glove_id;
  GloveKey key{};
  std::optional<ReplayMark> resume;  ///< the newest (boot, seq) accepted when last saved
};

/// DATA_DIR/pairing-OPERATOR.json
std::string pairing_path(const std::string& data_dir, const std::string& operator_name);

/// The pairing in path, or nullopt when there is none. Throws std::runtime_error naming the file
/// when it is not a valid pairing or other users may read it.
std::optional<GlovePairing> load_pairing(const std::string& path);
/// Writes it (mode 0600, atomically).
void save_pairing(const std::string& path, const GlovePairing& p);

/// A new key from the operating system's random source (libsodium's randombytes).
GloveKey generate_glove_key();

}  // namespace g2u::app
