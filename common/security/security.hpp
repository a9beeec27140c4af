#pragma once
// DDS Security (OMG DDS Security 1.1) with Fast DDS's builtin plugins: authentication (PKI-DH: X.509 identity
// certificates of one authority), access control (Access-Permissions: a signed governance and a signed
// permissions document) and encryption (AES-GCM-GMAC). A participant takes one identity folder made by
// deploy/security/make-security.sh, holding:
//   identity_ca.pem     the authority that signed every participant's certificate
//   cert.pem, key.pem   this participant's certificate (subject CN=softloop-<identity>) and its private key
//   permissions_ca.pem  the authority that signed the two policy documents
//   governance.p7s      what the domain protects (S/MIME signed XML)
//   permissions.p7s     which identity may publish and subscribe which topic (S/MIME signed XML)

#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace softloop::security {

// The files of the identity folder `dir`, in the order above.
inline constexpr const char* kIdentityFiles[] = {"identity_ca.pem", "cert.pem", "key.pem",
                                                 "permissions_ca.pem", "governance.p7s", "permissions.p7s"};

// Throws std::runtime_error naming `dir` and the file when the folder or one of its files is missing or unreadable.
void check_identity(const std::string& dir);

// Sets the dds.sec.* properties of `qos` so that the participant authenticates as the identity of `dir`, and
// checks that every file exists and is readable first: std::runtime_error names the flag, the folder and the file
// (Fast DDS itself only logs and refuses to create the participant).
void enable(const std::string& dir, eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace softloop::security
