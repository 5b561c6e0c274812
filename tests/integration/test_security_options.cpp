// common/dds/security: the option/environment pair, the keystore's files and the properties
// (no DDS traffic; the keystore is a folder of placeholder files made here).

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "dds/security.hpp"

namespace {

namespace fs = std::filesystem;
using delta::dds::SecuritySettings;

class SecurityOptions : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* v : {"DELTA_SECURITY", "DELTA_SECURITY_ROLE", "DELTA_SECURITY_PROTECTION"})
      unsetenv(v);
    dir_ = fs::temp_directory_path() / ("delta-secopt-" + std::to_string(getpid()));
    fs::create_directories(dir_ / "ca");
    fs::create_directories(dir_ / "planner");
    for (const char* f :
         {"ca/identity_ca.pem", "ca/permissions_ca.pem", "governance.p7s", "governance-sign.p7s",
          "planner/cert.pem", "planner/key.pem", "planner/permissions.p7s"}) {
      std::ofstream(dir_ / f) << "x";
    }
  }
  void TearDown() override {
    for (const char* v : {"DELTA_SECURITY", "DELTA_SECURITY_ROLE", "DELTA_SECURITY_PROTECTION"})
      unsetenv(v);
    fs::remove_all(dir_);
  }
  SecuritySettings settings(const std::string& role = "planner",
                            const std::string& prot = "encrypt") {
    SecuritySettings s;
    s.dir = dir_.string();
    s.role = role;
    s.protection = prot;
    return s;
  }
  static std::string error_of(const SecuritySettings& s) {
    try {
      delta::dds::keystore_files(s);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(SecurityOptions, OffWithoutKeystore) {
  delta::dds::set_default_security_role("planner");
  const SecuritySettings s = delta::dds::security_settings();
  EXPECT_FALSE(s.enabled());
  eprosima::fastdds::dds::DomainParticipantQos qos;
  const auto before = qos.properties().properties().size();
  delta::dds::apply_security(s, qos);
  EXPECT_EQ(qos.properties().properties().size(), before);
}

TEST_F(SecurityOptions, EnvironmentAndDefaultRole) {
  setenv("DELTA_SECURITY", dir_.c_str(), 1);
  delta::dds::set_default_security_role("planner");
  SecuritySettings s = delta::dds::security_settings();
  EXPECT_EQ(s.dir, dir_.string());
  EXPECT_EQ(s.role, "planner");
  EXPECT_EQ(s.protection, "encrypt");
  setenv("DELTA_SECURITY_ROLE", "monitor", 1);
  setenv("DELTA_SECURITY_PROTECTION", "sign", 1);
  s = delta::dds::security_settings();
  EXPECT_EQ(s.role, "monitor");
  EXPECT_EQ(s.protection, "sign");
}

TEST_F(SecurityOptions, UnknownRoleAndProtectionNameTheVariable) {
  setenv("DELTA_SECURITY", dir_.c_str(), 1);
  setenv("DELTA_SECURITY_ROLE", "root", 1);
  try {
    delta::dds::security_settings();
    FAIL() << "accepted role root";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("DELTA_SECURITY_ROLE = 'root'"), std::string::npos)
        << e.what();
  }
  setenv("DELTA_SECURITY_ROLE", "planner", 1);
  setenv("DELTA_SECURITY_PROTECTION", "none", 1);
  EXPECT_THROW(delta::dds::security_settings(), std::invalid_argument);
}

TEST_F(SecurityOptions, MissingOrUnreadableFileIsNamed) {
  EXPECT_EQ(error_of(settings()), "");
  fs::remove(dir_ / "planner" / "key.pem");
  const std::string e = error_of(settings());
  EXPECT_NE(e.find("private key of role planner"), std::string::npos) << e;
  EXPECT_NE(e.find((dir_ / "planner" / "key.pem").string()), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
  std::ofstream(dir_ / "planner" / "key.pem");  // empty
  EXPECT_NE(error_of(settings()).find("cannot be read"), std::string::npos);
  fs::remove(dir_ / "governance-sign.p7s");
  EXPECT_NE(error_of(settings("planner", "sign")).find("governance-sign.p7s"), std::string::npos);
  EXPECT_NE(error_of(settings("executor")).find("executor/cert.pem"), std::string::npos);
  SecuritySettings nowhere = settings();
  nowhere.dir = (dir_ / "nope").string();
  EXPECT_NE(error_of(nowhere).find("is not a folder"), std::string::npos);
}

TEST_F(SecurityOptions, PropertiesUseAbsoluteFileUris) {
  eprosima::fastdds::dds::DomainParticipantQos qos;
  delta::dds::apply_security(settings(), qos);
  std::map<std::string, std::string> p;
  for (const auto& prop : qos.properties().properties()) p[prop.name()] = prop.value();
  EXPECT_EQ(p["dds.sec.auth.plugin"], "builtin.PKI-DH");
  EXPECT_EQ(p["dds.sec.access.plugin"], "builtin.Access-Permissions");
  EXPECT_EQ(p["dds.sec.crypto.plugin"], "builtin.AES-GCM-GMAC");
  EXPECT_EQ(p["dds.sec.auth.builtin.PKI-DH.private_key"],
            "file://" + (dir_ / "planner" / "key.pem").string());
  EXPECT_EQ(p["dds.sec.access.builtin.Access-Permissions.governance"].rfind("file:///", 0), 0u);
}

}  // namespace
