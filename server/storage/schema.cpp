// Opening the session database and its schema migrations.
#include "storage/schema.hpp"

#include <sqlite3.h>
#include <sys/stat.h>

#include <filesystem>
#include <functional>
#include <vector>

#include "storage/storage_types.hpp"

namespace g2u::storage {
namespace {

// Migration i brings the schema from version i to i + 1. Append; never edit a released step.
const std::vector<const char*>& migrations() {
  static const std::vector<const char*> steps = {
      // 0 -> 1: the first schema.
      R"sql(
      CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
      CREATE TABLE operators(
        name TEXT PRIMARY KEY,
        profile_json TEXT NOT NULL,
        updated_unix_ms INTEGER NOT NULL);
      CREATE TABLE sessions(
        id INTEGER PRIMARY KEY,
        started_unix_ms INTEGER NOT NULL,
        start_us INTEGER NOT NULL,
        ended_unix_ms INTEGER,
        end_us INTEGER,
        last_us INTEGER NOT NULL,
        glove_id TEXT NOT NULL,
        uav_link TEXT NOT NULL,
        config_json TEXT NOT NULL,
        software_version TEXT NOT NULL,
        notes TEXT NOT NULL DEFAULT '',
        interrupted INTEGER NOT NULL DEFAULT 0,
        end_reason TEXT,
        frames INTEGER NOT NULL DEFAULT 0,
        frames_lost INTEGER NOT NULL DEFAULT 0,
        distance_m REAL NOT NULL DEFAULT 0,
        max_speed_m_s REAL NOT NULL DEFAULT 0,
        haptic_warnings INTEGER NOT NULL DEFAULT 0,
        gestures INTEGER NOT NULL DEFAULT 0,
        dropped INTEGER NOT NULL DEFAULT 0,
        bytes INTEGER NOT NULL DEFAULT 0);
      CREATE INDEX sessions_by_start ON sessions(started_unix_ms);
      CREATE TABLE chunks(
        id INTEGER PRIMARY KEY,
        session_id INTEGER NOT NULL,
        stream INTEGER NOT NULL,
        t0_us INTEGER NOT NULL,
        t1_us INTEGER NOT NULL,
        rows INTEGER NOT NULL,
        raw_bytes INTEGER NOT NULL,
        codec_reset INTEGER NOT NULL DEFAULT 0,
        data BLOB NOT NULL);
      CREATE INDEX chunks_by_time ON chunks(session_id, stream, t0_us);
      CREATE TABLE events(
        id INTEGER PRIMARY KEY,
        session_id INTEGER NOT NULL,
        t_us INTEGER NOT NULL,
        kind TEXT NOT NULL,
        json TEXT NOT NULL);
      CREATE INDEX events_by_time ON events(session_id, t_us);
      )sql",
      // 1 -> 2: the console's state at the session's start (a session may begin mid-flight).
      R"sql(
      ALTER TABLE sessions ADD COLUMN start_state BLOB;
      )sql",
  };
  return steps;
}

void ensure_directory(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec) {
    throw StartupError("cannot create the directory " + parent.string() + " for the session database " +
                       path + ": " + ec.message() +
                       "; create it, or pass --db PATH to put the database elsewhere");
  }
}

// A file whose write permission bits are all clear is treated as read-only even for root:
// the user marked it so.
bool marked_read_only(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && (st.st_mode & 0222) == 0;
}

[[noreturn]] void read_only_error(const std::string& path) {
  throw StartupError("the session database " + path +
                     " is read-only: make it writable (chmod u+w and check the directory), or pass --db PATH "
                     "to record into another file");
}

void migrate(sql::Db& db, const std::string& path) {
  const auto version = db.scalar_int("PRAGMA user_version");
  const auto target = static_cast<std::int64_t>(migrations().size());
  if (version > target) {
    throw StartupError("the session database " + path + " has schema version " + std::to_string(version) +
                       ", newer than this g2u supports (" + std::to_string(target) +
                       "): upgrade g2u, or pass --db PATH to use another file");
  }
  if (version == target) return;
  if (version == 0 && db.scalar_int("SELECT count(*) FROM sqlite_master") == 0) {
    db.exec("PRAGMA auto_vacuum = INCREMENTAL; VACUUM");  // only possible before the first table
  }
  for (auto v = version; v < target; ++v) {
    sql::Transaction tx(db);
    db.exec(migrations()[static_cast<std::size_t>(v)]);
    db.exec("PRAGMA user_version = " + std::to_string(v + 1));
    sql::Statement st(db,
                      "INSERT INTO meta(key, value) VALUES('schema_version', ?1) "
                      "ON CONFLICT(key) DO UPDATE SET value = excluded.value");
    st.bind_text(1, std::to_string(v + 1)).run();
    tx.commit();
  }
}

}  // namespace

void throw_startup_error(const std::string& path, const sql::Error& e) {
  const int primary = e.code() & 0xff;
  switch (primary) {
    case SQLITE_NOTADB:
    case SQLITE_CORRUPT:
      throw StartupError(path + " is not a g2u session database (or it is corrupt: " + e.what() +
                         "): move it away (a new one is created in its place), or pass --db PATH");
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      throw StartupError("the session database " + path +
                         " is locked: is another g2u serve running? Stop it, or pass --db PATH");
    case SQLITE_READONLY:
      read_only_error(path);
    case SQLITE_CANTOPEN:
    case SQLITE_PERM:
      throw StartupError("cannot open the session database " + path + " (" + e.what() +
                         "): check the path and its permissions, or pass --db PATH");
    case SQLITE_FULL:
      throw StartupError("the disk holding the session database " + path +
                         " is full: free some space, or pass --db PATH");
    default:
      throw StartupError("cannot use the session database " + path + ": " + e.what() +
                         "; pass --db PATH to use another file");
  }
}

std::unique_ptr<sql::Db> open_database(const std::string& path) {
  ensure_directory(path);
  if (marked_read_only(path)) read_only_error(path);
  try {
    auto db = std::make_unique<sql::Db>(path, sql::OpenMode::read_write_create);
    if (db->read_only()) read_only_error(path);
    sqlite3_busy_timeout(db->handle(), 5000);
    // Reading the header first turns "not a database" into a clear error before any pragma.
    db->scalar_int("SELECT count(*) FROM sqlite_master");
    db->exec("PRAGMA journal_mode = WAL");
    db->exec("PRAGMA synchronous = NORMAL");
    migrate(*db, path);
    if (db->scalar_text("PRAGMA journal_mode") != "wal") {
      throw StartupError("the session database " + path +
                         " cannot use write-ahead logging (is it on a network file system?): pass --db PATH "
                         "on a local disk");
    }
    return db;
  } catch (const sql::Error& e) {
    throw_startup_error(path, e);
  }
}

}  // namespace g2u::storage
