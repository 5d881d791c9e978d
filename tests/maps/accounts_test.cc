#include "maps/accounts.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "tests/maps/test_db.h"

namespace autochair::maps {
namespace {

class AccountsTest : public TestDbFixture {};

TEST_F(AccountsTest, TokensAuthenticateUntilRevoked) {
  AccountStore accounts(*db_);
  auto token = accounts.CreateToken("alice", Role::kOperator, "cli");
  ASSERT_TRUE(token.ok()) << token.status().ToString();
  EXPECT_EQ(token->rfind("ach_", 0), 0u);
  auto who = accounts.Authenticate(*token);
  ASSERT_TRUE(who.ok());
  EXPECT_EQ(who->name, "alice");
  EXPECT_EQ(who->role, Role::kOperator);
  EXPECT_EQ(accounts.Authenticate(*token + "x").status().code(), "unauthenticated");
  EXPECT_EQ(accounts.Authenticate("").status().code(), "unauthenticated");
  // A second token for the same account, and none with another role.
  auto second = accounts.CreateToken("alice", Role::kOperator, "cli");
  ASSERT_TRUE(second.ok());
  EXPECT_NE(*second, *token);
  EXPECT_EQ(accounts.CreateToken("alice", Role::kViewer, "cli").status().code(), "conflict");
  EXPECT_EQ(*accounts.CountWithLiveTokens(), 1);

  ASSERT_TRUE(accounts.Revoke("alice", "cli").ok());
  EXPECT_EQ(accounts.Authenticate(*token).status().code(), "unauthenticated");
  EXPECT_EQ(accounts.Authenticate(*second).status().code(), "unauthenticated");
  EXPECT_EQ(accounts.Revoke("nobody", "cli").code(), "not_found");
  EXPECT_EQ(*accounts.CountWithLiveTokens(), 0);
  auto list = accounts.List();
  ASSERT_TRUE(list.ok());
  ASSERT_EQ(list->size(), 1u);
  EXPECT_EQ((*list)[0].active_tokens, 0);
}

TEST_F(AccountsTest, OnlyTheHashIsStored) {
  AccountStore accounts(*db_);
  auto token = accounts.CreateToken("bob", Role::kRider, "cli");
  ASSERT_TRUE(token.ok());
  sqlite3_stmt* stmt = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db_->handle(), "SELECT sha256_hex FROM tokens", -1, &stmt, nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  const std::string stored = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
  sqlite3_finalize(stmt);
  EXPECT_EQ(stored, Sha256Hex(*token));
  EXPECT_EQ(stored.find(token->substr(4)), std::string::npos);
  // The well-known test vector.
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST_F(AccountsTest, RolesParse) {
  EXPECT_EQ(ParseRole("rider"), Role::kRider);
  EXPECT_FALSE(ParseRole("admin").has_value());
  EXPECT_EQ(ToString(Role::kViewer), "viewer");
}

}  // namespace
}  // namespace autochair::maps
