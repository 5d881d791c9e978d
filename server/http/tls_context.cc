#include "server/http/tls_context.h"

#include <openssl/err.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "server/http/http_server_options.h"

namespace autochair::server {
namespace {

namespace ssl = boost::asio::ssl;

nav::Status Refuse(const std::string& message) {
  return nav::Status::Error("invalid_config", message);
}

// A regular file this process can read.
nav::Status CheckReadable(const char* key, const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    return Refuse(std::string(key) + ": cannot read '" + path + "': no such file");
  }
  if (!std::filesystem::is_regular_file(status)) {
    return Refuse(std::string(key) + ": '" + path + "' is not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in || in.peek() == std::ifstream::traits_type::eof()) {
    const int err = errno;
    return Refuse(std::string(key) + ": cannot read '" + path +
                  "': " + (in ? std::string("the file is empty") : std::strerror(err)));
  }
  return nav::Status::Ok();
}

}  // namespace

nav::Result<std::shared_ptr<ssl::context>> MakeTlsContext(const std::string& cert_path,
                                                          const std::string& key_path) {
  if (cert_path.empty() != key_path.empty()) {
    return Refuse(std::string(cert_path.empty() ? "tls_cert" : "tls_key") +
                  " is missing: set tls_cert and tls_key together (HTTPS) or neither (plain HTTP)");
  }
  if (auto s = CheckReadable("tls_cert", cert_path); !s.ok()) return s;
  if (auto s = CheckReadable("tls_key", key_path); !s.ok()) return s;

  auto ctx = std::make_shared<ssl::context>(ssl::context::tls_server);
  ctx->set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 |
                   ssl::context::no_sslv3 | ssl::context::no_tlsv1 | ssl::context::no_tlsv1_1 |
                   ssl::context::no_compression | ssl::context::single_dh_use);
  SSL_CTX_set_min_proto_version(ctx->native_handle(), TLS1_2_VERSION);
  SSL_CTX_set_options(ctx->native_handle(), SSL_OP_NO_RENEGOTIATION);
  // Never prompt on the terminal for a passphrase: an encrypted key fails to load instead.
  ctx->set_password_callback(
      [](std::size_t, ssl::context::password_purpose) { return std::string(); });
  boost::system::error_code ec;
  ctx->use_certificate_chain_file(cert_path, ec);
  if (ec) {
    return Refuse("tls_cert: '" + cert_path + "' is not a PEM certificate: " + ec.message());
  }
  ctx->use_private_key_file(key_path, ssl::context::pem, ec);
  if (ec && ERR_GET_LIB(static_cast<unsigned long>(ec.value())) == ERR_LIB_X509 &&
      ERR_GET_REASON(static_cast<unsigned long>(ec.value())) == X509_R_KEY_VALUES_MISMATCH) {
    return Refuse("tls_key: '" + key_path + "' is not the private key of the certificate in '" +
                  cert_path + "'");
  }
  if (ec) {
    return Refuse("tls_key: '" + key_path +
                  "' is not an unencrypted PEM private key: " + ec.message());
  }
  if (SSL_CTX_check_private_key(ctx->native_handle()) != 1) {
    return Refuse("tls_key: '" + key_path + "' is not the private key of the certificate in '" +
                  cert_path + "'");
  }
  return ctx;
}

nav::Status CheckTlsFiles(const std::string& cert_path, const std::string& key_path) {
  if (cert_path.empty() && key_path.empty()) return nav::Status::Ok();
  auto ctx = MakeTlsContext(cert_path, key_path);
  return ctx.ok() ? nav::Status::Ok() : ctx.status();
}

}  // namespace autochair::server
