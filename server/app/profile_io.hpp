// Where an operator's calibration profile is kept (docs/operator-guide.md, "Calibration"): in the
// session database when the console records, else as profile-OPERATOR.json in the data folder. A
// profile file of an older console is imported into the database once.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace g2u::storage {
class ProfileStore;
}

namespace g2u::app {

class ProfileIo {
 public:
  /// db_path empty: files only. Opening the database throws std::runtime_error with its path.
  ProfileIo(std::string db_path, std::string data_dir);
  ~ProfileIo();
  ProfileIo(const ProfileIo&) = delete;
  ProfileIo& operator=(const ProfileIo&) = delete;

  /// The operator's profile, if any. Throws std::runtime_error for a file that is not JSON.
  std::optional<nlohmann::json> load(const std::string& operator_name);
  /// Saves it; returns where, for the operator ("database D, operator 'O'" or the file's path).
  std::string save(const std::string& operator_name, const nlohmann::json& profile);

 private:
  std::string file_for(const std::string& operator_name) const;

  std::string db_path_;
  std::string data_dir_;
  std::unique_ptr<storage::ProfileStore> store_;
};

}  // namespace g2u::app
