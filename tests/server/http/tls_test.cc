// Optional TLS (issue 11): server.http.tls_cert/tls_key are checked at load, and with them the
// listener serves HTTPS and WSS, and refuses plain HTTP. The certificate is made here, with
// OpenSSL's C API, so the test needs no tool.
#include <gmock/gmock.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <fstream>
#include <thread>

#include "server/config/config.h"
#include "server/http/http_listener.h"
#include "server/http/tls_context.h"
#include "tests/server/api/api_fixture.h"

namespace autochair::server {
namespace {

namespace beast = boost::beast;
namespace ssl = boost::asio::ssl;
namespace websocket = beast::websocket;
using ::testing::HasSubstr;
using tcp = boost::asio::ip::tcp;

struct PemPair {
  std::string cert;
  std::string key;
};

std::string BioText(BIO* bio) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio, &data);
  std::string out(data, static_cast<std::size_t>(n));
  BIO_free(bio);
  return out;
}

// A self-signed P-256 certificate for 127.0.0.1 and localhost, valid for an hour; the key in
// clear, or encrypted with `passphrase` when one is given.
PemPair MakeSelfSigned(const std::string& passphrase = "") {
  EVP_PKEY* pkey = nullptr;
  EVP_PKEY_CTX* pctx = EVP_PKEY_CTX_new_id(EVP_PKEY_EC, nullptr);
  EVP_PKEY_keygen_init(pctx);
  EVP_PKEY_CTX_set_ec_paramgen_curve_nid(pctx, NID_X9_62_prime256v1);
  EVP_PKEY_keygen(pctx, &pkey);
  EVP_PKEY_CTX_free(pctx);

  X509* x = X509_new();
  X509_set_version(x, 2);
  ASN1_INTEGER_set(X509_get_serialNumber(x), 1);
  X509_gmtime_adj(X509_getm_notBefore(x), -60);
  X509_gmtime_adj(X509_getm_notAfter(x), 3600);
  X509_set_pubkey(x, pkey);
  X509_NAME* name = X509_get_subject_name(x);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC,
                             reinterpret_cast<const unsigned char*>("localhost"), -1, -1, 0);
  X509_set_issuer_name(x, name);
  X509V3_CTX v3;
  X509V3_set_ctx_nodb(&v3);
  X509V3_set_ctx(&v3, x, x, nullptr, nullptr, 0);
  for (const auto& [nid, value] :
       {std::pair<int, const char*>{NID_subject_alt_name, "IP:127.0.0.1,DNS:localhost"},
        {NID_basic_constraints, "critical,CA:TRUE"}}) {
    X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &v3, nid, value);
    X509_add_ext(x, ext, -1);
    X509_EXTENSION_free(ext);
  }
  X509_sign(x, pkey, EVP_sha256());

  PemPair out;
  BIO* cert = BIO_new(BIO_s_mem());
  PEM_write_bio_X509(cert, x);
  out.cert = BioText(cert);
  BIO* key = BIO_new(BIO_s_mem());
  if (passphrase.empty()) {
    PEM_write_bio_PrivateKey(key, pkey, nullptr, nullptr, 0, nullptr, nullptr);
  } else {
    PEM_write_bio_PrivateKey(key, pkey, EVP_aes_128_cbc(),
                             reinterpret_cast<const unsigned char*>(passphrase.data()),
                             static_cast<int>(passphrase.size()), nullptr, nullptr);
  }
  out.key = BioText(key);
  X509_free(x);
  EVP_PKEY_free(pkey);
  return out;
}

class TlsFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("tls_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    pair_ = MakeSelfSigned();
    ASSERT_THAT(pair_.cert, HasSubstr("BEGIN CERTIFICATE"));
    ASSERT_THAT(pair_.key, HasSubstr("PRIVATE KEY"));
    cert_ = Write("cert.pem", pair_.cert);
    key_ = Write("key.pem", pair_.key);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const auto path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path.string();
  }
  nav::Result<Config> Parse(const std::string& cert, const std::string& key) {
    nlohmann::json http = nlohmann::json::object();
    if (!cert.empty()) http["tls_cert"] = cert;
    if (!key.empty()) http["tls_key"] = key;
    return ParseConfig(nlohmann::json{{"server", {{"http", http}}}}.dump(), "cfg.json");
  }
  std::string ParseError(const std::string& cert, const std::string& key) {
    auto config = Parse(cert, key);
    return config.ok() ? "ok" : config.status().message();
  }

  std::filesystem::path dir_;
  PemPair pair_;
  std::string cert_, key_;
};

TEST_F(TlsFiles, ConfigTakesBothOrNeitherAndNamesTheBadFile) {
  auto both = Parse(cert_, key_);
  ASSERT_TRUE(both.ok()) << both.status().ToString();
  EXPECT_EQ(both->server.http.tls_cert, cert_);
  EXPECT_TRUE(both->server.http.tls());
  auto neither = Parse("", "");
  ASSERT_TRUE(neither.ok());
  EXPECT_FALSE(neither->server.http.tls());

  EXPECT_THAT(ParseError(cert_, ""), HasSubstr("tls_key is missing"));
  EXPECT_THAT(ParseError("", key_), HasSubstr("tls_cert is missing"));
  EXPECT_THAT(ParseError(cert_, ""), HasSubstr("cfg.json: server.http"));
  const std::string missing = (dir_ / "nope.pem").string();
  EXPECT_THAT(ParseError(missing, key_), HasSubstr("tls_cert: cannot read '" + missing + "'"));
  EXPECT_THAT(ParseError(cert_, missing), HasSubstr("tls_key: cannot read '" + missing + "'"));
  EXPECT_THAT(ParseError(dir_.string(), key_), HasSubstr("is not a file"));
  const std::string empty = Write("empty.pem", "");
  EXPECT_THAT(ParseError(cert_, empty), HasSubstr("tls_key: cannot read '" + empty + "'"));
  const std::string junk = Write("junk.pem", "not a certificate\n");
  EXPECT_THAT(ParseError(junk, key_),
              HasSubstr("tls_cert: '" + junk + "' is not a PEM certificate"));
  // The key and certificate swapped, a key of another certificate, an encrypted key.
  EXPECT_THAT(ParseError(key_, cert_), HasSubstr("tls_cert: '" + key_ + "'"));
  const std::string other = Write("other.pem", MakeSelfSigned().key);
  EXPECT_THAT(ParseError(cert_, other),
              HasSubstr("tls_key: '" + other + "' is not the private key of the certificate"));
  const std::string locked = Write("locked.pem", MakeSelfSigned("secret").key);
  EXPECT_THAT(ParseError(cert_, locked), HasSubstr("tls_key: '" + locked + "'"));
}

TEST_F(TlsFiles, TheListenerRefusesFilesThatDoNotLoad) {
  boost::asio::io_context ioc;
  RequestHandler handler;
  HttpServerOptions options;
  options.bind_address = "127.0.0.1";
  options.port = 0;
  options.tls_cert = cert_;
  options.tls_key = Write("junk.pem", "junk");
  auto listener = HttpListener::Open(ioc, options, handler);
  ASSERT_FALSE(listener.ok());
  EXPECT_THAT(listener.status().message(), HasSubstr("server.http.tls_key"));
  EXPECT_THAT(listener.status().message(), HasSubstr(options.tls_key));
  options.tls_key = key_;
  auto good = HttpListener::Open(ioc, options, handler);
  ASSERT_TRUE(good.ok()) << good.status().ToString();
  EXPECT_TRUE((*good)->tls());
  options.tls_cert = options.tls_key = "";
  auto plain = HttpListener::Open(ioc, options, handler);
  ASSERT_TRUE(plain.ok());
  EXPECT_FALSE((*plain)->tls());
}

// The real API behind a TLS listener on loopback.
class TlsLoopbackTest : public api::ApiFixture {
 protected:
  void SetUp() override {
    ApiFixture::SetUp();
    pair_ = MakeSelfSigned();
    std::ofstream(dir_ / "cert.pem") << pair_.cert;
    std::ofstream(dir_ / "key.pem") << pair_.key;
    HttpServerOptions http;
    http.tls_cert = (dir_ / "cert.pem").string();
    http.tls_key = (dir_ / "key.pem").string();
    Listen(*api_, http);
    // The client trusts exactly the test's certificate and checks the name in it.
    client_ctx_.set_verify_mode(ssl::verify_peer);
    client_ctx_.add_certificate_authority(boost::asio::buffer(pair_.cert));
  }
  void TearDown() override {
    StopListening();
    ApiFixture::TearDown();
  }
  tcp::endpoint Endpoint() const {
    return {boost::asio::ip::make_address("127.0.0.1"), listener_->port()};
  }
  void Connect(beast::ssl_stream<beast::tcp_stream>& stream) {
    beast::get_lowest_layer(stream).expires_after(std::chrono::seconds(10));
    beast::get_lowest_layer(stream).connect(Endpoint());
    stream.set_verify_callback(ssl::host_name_verification("127.0.0.1"));
    stream.handshake(ssl::stream_base::client);
  }
  Response Https(http::verb method, const std::string& target, const std::string& token,
                 const std::string& body = "") {
    boost::asio::io_context io;
    beast::ssl_stream<beast::tcp_stream> stream(io, client_ctx_);
    Connect(stream);
    Request req{method, target, 11};
    req.set(http::field::host, "127.0.0.1");
    if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
    req.set(http::field::content_type, "application/json");
    req.body() = body;
    req.prepare_payload();
    http::write(stream, req);
    beast::flat_buffer buffer;
    Response res;
    http::read(stream, buffer, res);
    beast::error_code ec;
    stream.shutdown(ec);
    return res;
  }

  PemPair pair_;
  ssl::context client_ctx_{ssl::context::tls_client};
};

TEST_F(TlsLoopbackTest, HttpsAnswersWithTheConfiguredCertificate) {
  EXPECT_TRUE(listener_->tls());
  EXPECT_EQ(Https(http::verb::get, "/livez", "").body(), "ok\n");
  Response status = Https(http::verb::get, "/api/v1/status", viewer_);
  EXPECT_EQ(status.result(), http::status::ok);
  EXPECT_TRUE(Json(status).is_object());
  EXPECT_EQ(Https(http::verb::get, "/api/v1/status", "").result(), http::status::unauthorized);
  EXPECT_EQ(Https(http::verb::post, "/api/v1/maps", operator_, R"({"name":"x"})").result(),
            http::status::created);
  // Limits apply inside TLS as outside.
  EXPECT_EQ(Https(http::verb::post, "/api/v1/maps", operator_, std::string(8000, ' ')).result(),
            http::status::payload_too_large);
  // Keep-alive: several requests over one TLS session.
  boost::asio::io_context io;
  beast::ssl_stream<beast::tcp_stream> stream(io, client_ctx_);
  Connect(stream);
  beast::flat_buffer buffer;
  for (int i = 0; i < 3; ++i) {
    Request req{http::verb::get, "/livez", 11};
    req.set(http::field::host, "127.0.0.1");
    http::write(stream, req);
    Response res;
    http::read(stream, buffer, res);
    EXPECT_EQ(res.result(), http::status::ok) << i;
  }
}

TEST_F(TlsLoopbackTest, WssUpgradesAndStreamsTelemetry) {
  boost::asio::io_context io;
  websocket::stream<beast::ssl_stream<beast::tcp_stream>> ws(io, client_ctx_);
  Connect(ws.next_layer());
  ws.set_option(websocket::stream_base::decorator([&](websocket::request_type& req) {
    req.set(http::field::authorization, "Bearer " + viewer_);
    req.set(http::field::origin, "https://127.0.0.1");
    req.set(http::field::sec_websocket_protocol, api::kWsSubprotocol);
  }));
  websocket::response_type res;
  ws.handshake(res, "127.0.0.1", "/api/v1/ws");
  EXPECT_EQ(res.result(), http::status::switching_protocols);
  auto read = [&] {
    beast::flat_buffer b;
    ws.read(b);
    return nlohmann::json::parse(beast::buffers_to_string(b.data()));
  };
  const auto hello = read();
  EXPECT_EQ(hello["op"], "hello");
  EXPECT_EQ(hello["msg"]["account"], "vic");
  ws.write(boost::asio::buffer(std::string(R"({"op":"subscribe","id":1,"topic":"status"})")));
  EXPECT_EQ(read()["op"], "ack");
  clock_.Advance(runtime_->period());
  runtime_->Tick();
  api_->OnTick(runtime_->snapshot());
  for (;;) {
    const auto m = read();
    ASSERT_EQ(m["op"], "message");
    if (m["msg"]["tick"] == runtime_->state().tick) break;
  }
  EXPECT_EQ(api_->hub().clients(), 1);
  ws.close(websocket::close_code::normal);
}

TEST_F(TlsLoopbackTest, PlainHttpIsRefused) {
  for (const char* target : {"/livez", "/api/v1/status"}) {
    boost::asio::io_context io;
    beast::tcp_stream stream(io);
    stream.expires_after(std::chrono::seconds(10));
    stream.connect(Endpoint());
    Request req{http::verb::get, target, 11};
    req.set(http::field::host, "127.0.0.1");
    req.set(http::field::authorization, "Bearer " + viewer_);
    beast::error_code ec;
    http::write(stream, req, ec);
    beast::flat_buffer buffer;
    Response res;
    http::read(stream, buffer, res, ec);
    EXPECT_TRUE(ec) << target << " answered over plain HTTP: " << res.result_int();
    EXPECT_NE(ec, beast::error::timeout) << "the server should drop, not hang";
  }
  // A plain WebSocket is refused the same way.
  boost::asio::io_context io;
  websocket::stream<beast::tcp_stream> ws(io);
  ws.next_layer().expires_after(std::chrono::seconds(10));
  ws.next_layer().connect(Endpoint());
  beast::error_code ec;
  ws.handshake("127.0.0.1", "/api/v1/ws", ec);
  EXPECT_TRUE(ec);
  // HTTPS still works afterwards.
  EXPECT_EQ(Https(http::verb::get, "/livez", "").result(), http::status::ok);
}

TEST_F(TlsLoopbackTest, AClientThatDoesNotTrustTheCertificateFails) {
  ssl::context strict(ssl::context::tls_client);
  strict.set_verify_mode(ssl::verify_peer);  // no authority added: the self-signed cert fails
  boost::asio::io_context io;
  beast::ssl_stream<beast::tcp_stream> stream(io, strict);
  beast::get_lowest_layer(stream).expires_after(std::chrono::seconds(10));
  beast::get_lowest_layer(stream).connect(Endpoint());
  beast::error_code ec;
  stream.handshake(ssl::stream_base::client, ec);
  EXPECT_TRUE(ec);
  // The server shrugs it off.
  EXPECT_EQ(Https(http::verb::get, "/livez", "").result(), http::status::ok);
}

}  // namespace
}  // namespace autochair::server
