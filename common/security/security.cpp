#include "security/security.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace softloop::security {

namespace fs = std::filesystem;

namespace {

std::string file_uri(const std::string& dir, const char* name) {
  const fs::path p = fs::path(dir) / name;
  std::ifstream in(p);
  if (!in) {
    throw std::runtime_error("--security " + dir + ": " + p.string() +
                             " is missing or unreadable (make the folder with deploy/security/make-security.sh)");
  }
  return "file://" + fs::absolute(p).lexically_normal().string();  // file:///abs/path
}

}  // namespace

void check_identity(const std::string& dir) {
  if (!fs::is_directory(dir)) {
    throw std::runtime_error("--security " + dir + ": not a folder (make one with deploy/security/make-security.sh)");
  }
  for (const char* name : kIdentityFiles) file_uri(dir, name);
}

void enable(const std::string& dir, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  check_identity(dir);
  auto& p = qos.properties().properties();
  const auto set = [&p](const std::string& name, const std::string& value) { p.emplace_back(name, value); };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.", access = "dds.sec.access.builtin.Access-Permissions.";
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set(auth + "identity_ca", file_uri(dir, kIdentityFiles[0]));
  set(auth + "identity_certificate", file_uri(dir, kIdentityFiles[1]));
  set(auth + "private_key", file_uri(dir, kIdentityFiles[2]));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set(access + "permissions_ca", file_uri(dir, kIdentityFiles[3]));
  set(access + "governance", file_uri(dir, kIdentityFiles[4]));
  set(access + "permissions", file_uri(dir, kIdentityFiles[5]));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace softloop::security
