#pragma once
/// @file DDS Security of a participant: the six files of the Fast DDS builtin plugins (PKI-DH
/// authentication, Access-Permissions, AES-GCM-GMAC encryption) and the folder convention of
/// deploy/security/make-pki.sh, so one setting (`dds.security.dir`, `--secure DIR`) gives every
/// process its own identity: DIR/ca.pem, DIR/governance.p7s and DIR/<identity>/{cert.pem,
/// key.pem, permissions.p7s}.
#include <optional>
#include <string>

namespace ftwire::dds {

/// Switched on by participant properties. Paths are plain file paths (Fast DDS gets them as `file://PATH`).
struct SecurityConfig {
  bool enabled = false;
  std::string identity_ca;           ///< CA that issued every trusted identity (PEM)
  std::string identity_certificate;  ///< this participant's certificate (PEM, signed by identity_ca)
  std::string private_key;           ///< its private key (PEM)
  std::string permissions_ca;        ///< CA that signed governance and permissions (PEM)
  std::string governance;            ///< signed governance document (.p7s)
  std::string permissions;           ///< signed permissions document of this identity (.p7s)

  /// One line naming the first key whose file is missing (only when enabled), or nothing.
  [[nodiscard]] std::optional<std::string> validate() const;
};

/// Operator CLI's identity in a make-pki.sh folder (the services use their own names).
inline constexpr const char* kOperatorIdentity = "ftwire-operator";

/// The files of `identity` (e.g. "ftwire-arm") in a folder made by make-pki.sh; enabled.
SecurityConfig security_from_dir(const std::string& dir, const std::string& identity);

}  // namespace ftwire::dds
