// Retention of recorded sessions and session deletion.
#include "storage/retention.hpp"

#include <sqlite3.h>

#include <vector>

namespace g2u::storage {

bool delete_session(sql::Db& db, std::int64_t id) {
  const bool own = sqlite3_get_autocommit(db.handle()) != 0;
  std::optional<sql::Transaction> tx;
  if (own) tx.emplace(db);
  sql::Statement chunks(db, "DELETE FROM chunks WHERE session_id = ?1");
  chunks.bind(1, id).run();
  sql::Statement events(db, "DELETE FROM events WHERE session_id = ?1");
  events.bind(1, id).run();
  sql::Statement session(db, "DELETE FROM sessions WHERE id = ?1");
  session.bind(1, id).run();
  const bool found = db.changes() > 0;
  if (tx) tx->commit();
  return found;
}

std::int64_t used_bytes(sql::Db& db) {
  return (db.scalar_int("PRAGMA page_count") - db.scalar_int("PRAGMA freelist_count")) *
         db.scalar_int("PRAGMA page_size");
}

int apply_retention(sql::Db& db, const RecorderOptions& options, std::optional<std::int64_t> running,
                    std::int64_t now_unix_ms) {
  const std::int64_t keep = running.value_or(-1);
  int removed = 0;
  if (options.retention_max_age_days > 0) {
    const std::int64_t cutoff =
        now_unix_ms - static_cast<std::int64_t>(options.retention_max_age_days) * 86'400'000;
    std::vector<std::int64_t> old;
    sql::Statement st(
        db, "SELECT id FROM sessions WHERE end_us IS NOT NULL AND id != ?1 AND started_unix_ms < ?2");
    st.bind(1, keep).bind(2, cutoff);
    while (st.step()) old.push_back(st.int64(0));
    for (std::int64_t id : old) removed += delete_session(db, id) ? 1 : 0;
  }
  if (options.retention_max_bytes > 0) {
    sql::Statement oldest(db,
                          "SELECT id FROM sessions WHERE end_us IS NOT NULL AND id != ?1 "
                          "ORDER BY started_unix_ms, id LIMIT 1");
    while (used_bytes(db) > options.retention_max_bytes) {
      oldest.bind(1, keep);
      if (!oldest.step()) break;
      const std::int64_t id = oldest.int64(0);
      oldest.reset();
      removed += delete_session(db, id) ? 1 : 0;
    }
  }
  if (removed > 0) db.exec("PRAGMA incremental_vacuum");
  return removed;
}

}  // namespace g2u::storage
