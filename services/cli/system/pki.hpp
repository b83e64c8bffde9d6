#pragma once
/// @file The DDS Security files of a whole system: deploy/security/make-pki.sh, found beside the
/// installed CLI (share/ftwire/security) or in the source tree, run into a fresh folder.
#include <string>

namespace ftwire::cli::system {

/// Path of make-pki.sh; throws Abort when neither copy exists.
std::string make_pki_script();
/// Runs make-pki.sh DIR (DIR must not exist or be empty); throws Abort with its last error line.
void make_pki(const std::string& dir);

}  // namespace ftwire::cli::system
