// Thin RAII wrappers over the SQLite C API (connection, prepared statement, transaction); storage-internal.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;
struct sqlite3_blob;

namespace g2u::storage::sql {

/// A failed SQLite call: the message holds SQLite's text; code() the (extended) result code.
class Error : public std::runtime_error {
 public:
  Error(int code, const std::string& what) : std::runtime_error(what), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

/// Open flags (a subset of SQLite's).
enum class OpenMode : std::uint8_t { read_write_create, read_write, read_only };

/// One connection. Not thread-safe: one thread at a time (SQLite is built serialized, but
/// statements and transactions belong to one user).
class Db {
 public:
  Db(const std::string& path, OpenMode mode);
  ~Db();
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  /// Runs one or more statements without results. Throws Error.
  void exec(const std::string& sql);
  /// Runs a statement returning one integer (e.g. a PRAGMA); `fallback` when no row.
  std::int64_t scalar_int(const std::string& sql, std::int64_t fallback = 0);
  std::string scalar_text(const std::string& sql);
  std::int64_t last_insert_rowid() const;
  int changes() const;
  bool read_only() const;
  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }
  /// Throws Error(rc, context + ": " + sqlite message) when rc is not OK/ROW/DONE.
  void check(int rc, std::string_view context) const;

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

/// A prepared statement: bind (1-based), step, read columns (0-based), reset for reuse.
class Statement {
 public:
  Statement(Db& db, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, std::int64_t v);
  Statement& bind(int i, int v) { return bind(i, static_cast<std::int64_t>(v)); }
  Statement& bind(int i, double v);
  Statement& bind_text(int i, std::string_view v);
  Statement& bind_blob(int i, std::string_view v);
  Statement& bind_null(int i);
  /// True while a row is available; false when done. Throws Error.
  bool step();
  /// Steps a statement without result rows to completion, then resets it.
  void run();
  void reset();

  bool is_null(int c) const;
  std::int64_t int64(int c) const;
  double real(int c) const;
  std::string text(int c) const;
  /// Blob bytes (valid until the next step/reset).
  std::string_view blob(int c) const;

 private:
  Db& db_;
  sqlite3_stmt* st_ = nullptr;
};

/// Incremental read access to one blob cell (reads a part without loading the whole value).
class Blob {
 public:
  Blob(Db& db, const char* table, const char* column, std::int64_t rowid);
  ~Blob();
  Blob(const Blob&) = delete;
  Blob& operator=(const Blob&) = delete;
  std::size_t size() const;
  /// Appends bytes [offset, offset + n) to out. Throws Error.
  void read(std::size_t offset, std::size_t n, std::string& out);

 private:
  Db& db_;
  sqlite3_blob* blob_ = nullptr;
};

/// BEGIN IMMEDIATE on construction, ROLLBACK on destruction unless commit() was called.
class Transaction {
 public:
  explicit Transaction(Db& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Db& db_;
  bool done_ = false;
};

}  // namespace g2u::storage::sql
