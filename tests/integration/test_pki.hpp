// A test PKI made with the openssl CLI at test time, for the TLS tests of handd and handd-web.
#pragma once

#include <fstream>
#include <stdexcept>
#include <string>

#include "tests/integration/daemon_process.hpp"

namespace handd::testing {

// Made at test time with the openssl CLI: a CA, a server certificate it signed for the name
// "localhost" alone (no IP address), and a second CA that signed nothing of the daemon's.
struct TestPki {
    std::string dir, ca, other_ca, cert, key;
    explicit TestPki(const std::string& at)
        : dir(at) {
        ca = dir + "/ca.pem";
        other_ca = dir + "/other-ca.pem";
        cert = dir + "/server.pem";
        key = dir + "/server.key";
        std::ofstream(dir + "/san.cnf") << "subjectAltName=DNS:localhost\n";
        const std::string ec = " -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes ";
        const std::string d = " 2>&1 && cd " + dir + " && ";
        run("cd " + dir + " && openssl req -x509" + ec +
            "-keyout ca.key -out ca.pem -days 2 -subj /CN=handd-test-ca" + d + "openssl req" + ec +
            "-keyout server.key -out server.csr -subj /CN=localhost" + d +
            "openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial "
            "-out server.pem -days 2 -extfile san.cnf" +
            d + "openssl req -x509" + ec +
            "-keyout other-ca.key -out other-ca.pem -days 2 -subj /CN=handd-other-ca" + d +
            "openssl req" + ec + "-keyout client.key -out client.csr -subj /CN=viewer" + d +
            "openssl x509 -req -in client.csr -CA ca.pem -CAkey ca.key -CAcreateserial "
            "-out client.pem -days 2 2>&1");
    }
    static void run(const std::string& command) {
        int status = 0;
        const std::string out = runCommand(command, status);
        if (status != 0)
            throw std::runtime_error("openssl failed (" + command + "): " + out);
    }
};

} // namespace handd::testing
