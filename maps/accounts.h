#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "maps/database.h"
#include "nav/core/status.h"

namespace autochair::maps {

// Roles, least to most privileged: a role may do everything the roles before it may.
enum class Role { kViewer = 0, kRider = 1, kOperator = 2 };
std::string_view ToString(Role role);
std::optional<Role> ParseRole(std::string_view text);

struct Account {
  std::int64_t id = 0;
  std::string name;
  Role role = Role::kViewer;
  std::string created_utc;
  int active_tokens = 0;
};

// SHA-256 of the bytes as lowercase hex (OpenSSL).
std::string Sha256Hex(std::string_view bytes);

// Accounts and bearer tokens. A token is 32 random bytes (OpenSSL RAND_bytes) as URL-safe
// base64 behind the prefix "ach_"; only its SHA-256 is stored, so the database never holds
// a usable secret. Safe to call from any thread.
class AccountStore {
 public:
  explicit AccountStore(Database& db) : db_(db) {}

  // Creates a token for the account `name`, creating the account with `role` when absent.
  // An existing account keeps its role; asking for another role is a conflict. Returns the
  // token: the only time it exists in clear.
  nav::Result<std::string> CreateToken(const std::string& name, Role role,
                                       const std::string& actor);
  // Revokes every token of the account (its history stays). not_found for an unknown name.
  nav::Status Revoke(const std::string& name, const std::string& actor);
  // The account a live token belongs to; unauthenticated for an unknown or revoked token.
  nav::Result<Account> Authenticate(std::string_view token) const;
  nav::Result<std::vector<Account>> List() const;
  // Accounts that hold at least one live token.
  nav::Result<int> CountWithLiveTokens() const;

 private:
  Database& db_;
};

}  // namespace autochair::maps
