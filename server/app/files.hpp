// Small file helpers for start-up and settings (never used on the event loop's hot path).
#pragma once

#include <optional>
#include <string>

namespace g2u::app {

/// Whole file as text, or nullopt when it does not exist. Throws when it exists but cannot be read.
std::optional<std::string> read_text_file(const std::string& path);
/// Writes atomically (temp file + rename), creating parent folders. Throws naming the path.
void write_text_file(const std::string& path, const std::string& text);
/// As write_text_file, for secrets: the file is created with mode 0600 (owner read/write only).
void write_secret_file(const std::string& path, const std::string& text);
/// As read_text_file, for secrets (at most 64 KiB): throws when the file is readable or writable by
/// group or others ("chmod 600 PATH"), so a key that leaked to other users is not used silently.
std::optional<std::string> read_secret_file(const std::string& path);
/// The user's data folder for g2u: $G2U_DATA_DIR, else $XDG_DATA_HOME/g2u, else ~/.local/share/g2u.
std::string default_data_dir();
/// Wall-clock time in Unix milliseconds (session metadata only; never used by the pipeline).
std::int64_t unix_now_ms();

}  // namespace g2u::app
