// Reading a file that holds a key (docs/security.md "Keys"): like ssh with a private key, a file
// that group or others may access is refused rather than used, so a leaked key is never silent.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

namespace g2u {

/// The contents of the key file at `path`, or std::nullopt when it does not exist. Throws
/// std::runtime_error starting with `what` when it cannot be read, is not a regular file, is longer
/// than `max_bytes`, or gives group or others any access ("... (mode 0644): chmod 600 PATH"). The
/// mode is checked on the open file, so a file swapped in between cannot slip past.
std::optional<std::string> read_secret_file(const std::string& path, const std::string& what,
                                            std::size_t max_bytes);

}  // namespace g2u
