// Operators and their calibration profiles in the session database (with a one-time import of
// an older JSON profile file).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace g2u::storage {

namespace sql {
class Db;
}

class ProfileStore {
 public:
  /// Opens (and migrates) the database. Throws StartupError.
  explicit ProfileStore(const std::string& db_path);
  ~ProfileStore();
  ProfileStore(const ProfileStore&) = delete;
  ProfileStore& operator=(const ProfileStore&) = delete;

  std::optional<nlohmann::json> load_profile(const std::string& name) const;
  /// Inserts or replaces the operator's profile (updated time = now).
  void save_profile(const std::string& name, const nlohmann::json& profile);
  std::vector<std::string> operators() const;
  /// Moves an existing JSON profile file in, once: returns true when it was imported now; false
  /// when the file is absent, was imported before (by absolute path), or the operator already has
  /// a profile in the database (which wins). The file is left untouched. Throws StartupError
  /// when the file exists but is not a JSON object.
  bool import_profile_file(const std::string& name, const std::string& json_path);

 private:
  std::unique_ptr<sql::Db> db_;
};

}  // namespace g2u::storage
