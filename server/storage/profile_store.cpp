// Operators and their calibration profiles in the session database.
#include "storage/profile_store.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "storage/schema.hpp"
#include "storage/sqlite.hpp"
#include "storage/storage_types.hpp"

namespace g2u::storage {
namespace {

std::int64_t unix_ms_now() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

ProfileStore::ProfileStore(const std::string& db_path) : db_(open_database(db_path)) {}
ProfileStore::~ProfileStore() = default;

std::optional<nlohmann::json> ProfileStore::load_profile(const std::string& name) const {
  sql::Statement st(*db_, "SELECT profile_json FROM operators WHERE name = ?1");
  st.bind_text(1, name);
  if (!st.step()) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(st.text(0), nullptr, false);
  if (j.is_discarded()) return std::nullopt;
  return j;
}

void ProfileStore::save_profile(const std::string& name, const nlohmann::json& profile) {
  sql::Statement st(*db_,
                    "INSERT INTO operators(name, profile_json, updated_unix_ms) VALUES(?1, ?2, ?3) "
                    "ON CONFLICT(name) DO UPDATE SET profile_json = excluded.profile_json, "
                    "updated_unix_ms = excluded.updated_unix_ms");
  st.bind_text(1, name).bind_text(2, profile.dump()).bind(3, unix_ms_now()).run();
}

std::vector<std::string> ProfileStore::operators() const {
  std::vector<std::string> out;
  sql::Statement st(*db_, "SELECT name FROM operators ORDER BY name");
  while (st.step()) out.push_back(st.text(0));
  return out;
}

bool ProfileStore::import_profile_file(const std::string& name, const std::string& json_path) {
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(json_path, ec);
  if (ec || !std::filesystem::is_regular_file(abs, ec)) return false;
  const std::string key = "imported_profile_file:" + abs.string();
  sql::Statement seen(*db_, "SELECT 1 FROM meta WHERE key = ?1");
  seen.bind_text(1, key);
  if (seen.step()) return false;
  std::ifstream in(abs);
  std::stringstream ss;
  ss << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(ss.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    throw StartupError(
        "the profile file " + abs.string() +
        " is not a JSON object: fix it, or move it away (profiles now live in the session database)");
  }
  const bool imported = !load_profile(name);
  sql::Transaction tx(*db_);
  if (imported) save_profile(name, j);
  sql::Statement mark(*db_, "INSERT INTO meta(key, value) VALUES(?1, ?2)");
  mark.bind_text(1, key).bind_text(2, std::to_string(unix_ms_now())).run();
  tx.commit();
  return imported;
}

}  // namespace g2u::storage
