#include "maps/accounts.h"

#include <openssl/evp.h>
#include <openssl/rand.h>

#include <nlohmann/json.hpp>

#include "maps/sqlite_statement.h"

namespace autochair::maps {
namespace {

using nav::Result;
using nav::Status;
using Lock = std::lock_guard<std::mutex>;

constexpr std::string_view kTokenPrefix = "ach_";

std::string Base64Url(const unsigned char* data, std::size_t n) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
  std::string out;
  for (std::size_t i = 0; i < n; i += 3) {
    const std::uint32_t b = (std::uint32_t{data[i]} << 16) |
                            (i + 1 < n ? std::uint32_t{data[i + 1]} << 8 : 0) |
                            (i + 2 < n ? std::uint32_t{data[i + 2]} : 0);
    out += kAlphabet[(b >> 18) & 63];
    out += kAlphabet[(b >> 12) & 63];
    if (i + 1 < n) out += kAlphabet[(b >> 6) & 63];
    if (i + 2 < n) out += kAlphabet[b & 63];
  }
  return out;
}

Status WriteAudit(sqlite3* db, const std::string& actor, const std::string& action,
                  const std::string& detail) {
  Statement s(db, "INSERT INTO audit_log (time_utc, actor, action, detail) VALUES (?, ?, ?, ?)",
              "write audit log");
  s.Bind(1, NowUtc()).Bind(2, actor).Bind(3, action).Bind(4, detail);
  return s.Exec();
}

}  // namespace

std::string_view ToString(Role role) {
  switch (role) {
    case Role::kViewer:
      return "viewer";
    case Role::kRider:
      return "rider";
    case Role::kOperator:
      return "operator";
  }
  return "viewer";
}

std::optional<Role> ParseRole(std::string_view text) {
  for (Role r : {Role::kViewer, Role::kRider, Role::kOperator}) {
    if (ToString(r) == text) return r;
  }
  return std::nullopt;
}

std::string Sha256Hex(std::string_view bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < length; ++i) {
    out += kHex[digest[i] >> 4];
    out += kHex[digest[i] & 15];
  }
  return out;
}

Result<std::string> AccountStore::CreateToken(const std::string& name, Role role,
                                              const std::string& actor) {
  if (name.empty() || name.size() > 100) {
    return Status::Error("invalid_argument", "name must be 1 to 100 characters");
  }
  unsigned char random[32];
  if (RAND_bytes(random, sizeof random) != 1) {
    return Status::Error("storage_error", "the system random source failed");
  }
  const std::string token = std::string(kTokenPrefix) + Base64Url(random, sizeof random);
  Lock lock(db_.mutex());
  std::int64_t account_id = 0;
  {
    Statement find(db_.handle(), "SELECT id, role FROM accounts WHERE name = ?", "read account");
    find.Bind(1, name);
    if (find.Step()) {
      if (find.Text(1) != ToString(role)) {
        return Status::Error("conflict",
                             "account \"" + name + "\" exists with role " + find.Text(1));
      }
      account_id = find.Int(0);
    } else if (!find.status().ok()) {
      return find.status();
    }
  }
  if (account_id == 0) {
    Statement ins(db_.handle(), "INSERT INTO accounts (name, role, created_utc) VALUES (?, ?, ?)",
                  "create account");
    ins.Bind(1, name).Bind(2, ToString(role)).Bind(3, NowUtc());
    if (!ins.Exec().ok()) return ins.status();
    account_id = sqlite3_last_insert_rowid(db_.handle());
  }
  Statement tok(db_.handle(),
                "INSERT INTO tokens (account_id, sha256_hex, created_utc) VALUES (?, ?, ?)",
                "store token");
  tok.Bind(1, account_id).Bind(2, Sha256Hex(token)).Bind(3, NowUtc());
  if (!tok.Exec().ok()) return tok.status();
  (void)WriteAudit(db_.handle(), actor, "token.create",
                   nlohmann::json{{"account", name}, {"role", ToString(role)}}.dump());
  return token;
}

Status AccountStore::Revoke(const std::string& name, const std::string& actor) {
  Lock lock(db_.mutex());
  Statement find(db_.handle(), "SELECT id FROM accounts WHERE name = ?", "read account");
  find.Bind(1, name);
  if (!find.Step()) {
    if (!find.status().ok()) return find.status();
    return Status::Error("not_found", "account \"" + name + "\" does not exist");
  }
  Statement s(db_.handle(),
              "UPDATE tokens SET revoked_utc = ? WHERE account_id = ? AND revoked_utc IS NULL",
              "revoke tokens");
  s.Bind(1, NowUtc()).Bind(2, find.Int(0));
  if (!s.Exec().ok()) return s.status();
  return WriteAudit(db_.handle(), actor, "token.revoke", nlohmann::json{{"account", name}}.dump());
}

Result<Account> AccountStore::Authenticate(std::string_view token) const {
  auto refused = Status::Error("unauthenticated", "the token is unknown or revoked");
  if (token.substr(0, kTokenPrefix.size()) != kTokenPrefix || token.size() > 200) return refused;
  Lock lock(db_.mutex());
  Statement s(db_.handle(),
              "SELECT a.id, a.name, a.role, a.created_utc FROM tokens t JOIN accounts a ON a.id = "
              "t.account_id WHERE t.sha256_hex = ? AND t.revoked_utc IS NULL",
              "check token");
  s.Bind(1, Sha256Hex(token));
  if (!s.Step()) return s.status().ok() ? refused : s.status();
  return Account{s.Int(0), s.Text(1), ParseRole(s.Text(2)).value_or(Role::kViewer), s.Text(3), 1};
}

Result<std::vector<Account>> AccountStore::List() const {
  Lock lock(db_.mutex());
  Statement s(db_.handle(),
              "SELECT a.id, a.name, a.role, a.created_utc, (SELECT count(*) FROM tokens t WHERE "
              "t.account_id = a.id AND t.revoked_utc IS NULL) FROM accounts a ORDER BY a.id",
              "list accounts");
  std::vector<Account> out;
  while (s.Step()) {
    out.push_back({s.Int(0), s.Text(1), ParseRole(s.Text(2)).value_or(Role::kViewer), s.Text(3),
                   static_cast<int>(s.Int(4))});
  }
  if (!s.status().ok()) return s.status();
  return out;
}

Result<int> AccountStore::CountWithLiveTokens() const {
  Lock lock(db_.mutex());
  Statement s(db_.handle(),
              "SELECT count(DISTINCT account_id) FROM tokens WHERE revoked_utc IS NULL",
              "count accounts");
  if (!s.Step()) {
    if (!s.status().ok()) return s.status();
    return 0;
  }
  return static_cast<int>(s.Int(0));
}

}  // namespace autochair::maps
