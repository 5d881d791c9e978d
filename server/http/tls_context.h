#pragma once

#include <boost/asio/ssl/context.hpp>
#include <memory>
#include <string>

#include "nav/core/status.h"

namespace autochair::server {

// The listener's TLS settings from a PEM certificate (chain) file and its private key file:
// TLS 1.2 or newer, server side, no compression, no renegotiation. An encrypted key is refused
// (the server starts unattended: there is nobody to type a passphrase). Errors are
// invalid_config naming the key (tls_cert, tls_key) and the file.
nav::Result<std::shared_ptr<boost::asio::ssl::context>> MakeTlsContext(const std::string& cert_path,
                                                                       const std::string& key_path);

}  // namespace autochair::server
