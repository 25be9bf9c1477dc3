// Retention of recorded sessions (oldest first, never the running one) and session deletion.
#pragma once

#include <cstdint>
#include <optional>

#include "storage/recorder_options.hpp"
#include "storage/sqlite.hpp"

namespace g2u::storage {

/// Deletes one session with its chunks and events (caller's transaction or its own when none).
/// Returns false when there is no such session.
bool delete_session(sql::Db& db, std::int64_t id);

/// Bytes the database holds in used pages ((page_count - freelist_count) * page_size).
std::int64_t used_bytes(sql::Db& db);

/// Applies the age and size limits of options: deletes finished sessions, oldest first, never
/// `running` nor one still open; then returns the freed pages to the file system
/// (incremental vacuum). Returns the number of sessions deleted.
int apply_retention(sql::Db& db, const RecorderOptions& options, std::optional<std::int64_t> running,
                    std::int64_t now_unix_ms);

}  // namespace g2u::storage
