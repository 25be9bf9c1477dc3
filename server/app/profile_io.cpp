// Operator profiles in the database or the data folder (profile_io.hpp).
#include "app/profile_io.hpp"

#include <stdexcept>

#include "app/files.hpp"
#include "storage/profile_store.hpp"

namespace g2u::app {

ProfileIo::ProfileIo(std::string db_path, std::string data_dir)
    : db_path_(std::move(db_path)), data_dir_(std::move(data_dir)) {
  if (!db_path_.empty()) store_ = std::make_unique<storage::ProfileStore>(db_path_);
}

ProfileIo::~ProfileIo() = default;

std::string ProfileIo::file_for(const std::string& operator_name) const {
  return data_dir_ + "/profile-" + operator_name + ".json";
}

std::optional<nlohmann::json> ProfileIo::load(const std::string& operator_name) {
  const std::string file = file_for(operator_name);
  if (store_) {
    store_->import_profile_file(operator_name, file);
    return store_->load_profile(operator_name);
  }
  const auto text = read_text_file(file);
  if (!text) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded()) throw std::runtime_error(file + " is not valid JSON");
  return j;
}

std::string ProfileIo::save(const std::string& operator_name, const nlohmann::json& profile) {
  if (store_) {
    store_->save_profile(operator_name, profile);
    return "database " + db_path_ + ", operator '" + operator_name + "'";
  }
  std::string path = file_for(operator_name);
  write_text_file(path, profile.dump(2));
  return path;
}

}  // namespace g2u::app
