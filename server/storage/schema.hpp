// Opening the session database: directory creation, clear start-up errors, WAL settings and
// the schema migrations (PRAGMA user_version plus meta.schema_version).
#pragma once

#include <memory>
#include <string>

#include "storage/sqlite.hpp"

namespace g2u::storage {

/// The schema this build writes. A database with a higher version is refused.
inline constexpr int kSchemaVersion = 1;

/// Opens (creating the file and its parent directories when missing) and migrates the database
/// at path. WAL, synchronous=NORMAL, busy_timeout 5 s. Throws StartupError with a message that
/// names the path and what to do (read-only, corrupt or not a database, locked, newer schema).
std::unique_ptr<sql::Db> open_database(const std::string& path);

/// Wraps a SQLite error raised while opening path into a StartupError with advice.
[[noreturn]] void throw_startup_error(const std::string& path, const sql::Error& e);

}  // namespace g2u::storage
