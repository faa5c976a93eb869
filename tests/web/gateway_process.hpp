// Starts the real handd-web in front of a daemon on a free port, stops it at the end.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <sys/types.h>

namespace handd::testing {

class GatewayProcess {
public:
    // handd-web --connect `endpoint` --listen 127.0.0.1:0 plus `extra_args`; waits for the URL
    // it prints, http:// or https:// (throws if it exits or prints none within 10 s).
    // `nofile`: the child's RLIMIT_NOFILE (soft, hard; 0 leaves one as it is), set before it
    // execs.
    GatewayProcess(const std::string& endpoint, std::vector<std::string> extra_args = {},
                   std::pair<unsigned long, unsigned long> nofile = {0, 0});
    ~GatewayProcess();
    GatewayProcess(const GatewayProcess&) = delete;
    GatewayProcess& operator=(const GatewayProcess&) = delete;

    int port() const { return port_; }
    // With --tls-cert the gateway says https://, and its test certificate names localhost.
    std::string url() const {
        return tls_ ? "https://localhost:" + std::to_string(port_) + "/"
                    : "http://127.0.0.1:" + std::to_string(port_) + "/";
    }
    std::string log() const; // its stderr
    pid_t pid() const { return pid_; }

private:
    std::string dir_;
    int port_ = 0;
    bool tls_ = false;
    pid_t pid_ = -1;
};

// What comes back to `request`, sent as it is, until the server closes or `timeout_ms`; empty
// when the connection failed.
std::string httpExchange(int port, const std::string& request, int timeout_ms = 5000);
// The whole response to `GET target` with `extra_headers` (raw lines, each ending CRLF), read
// until the server closes or `timeout_ms`; empty when the connection failed.
std::string httpGet(int port, const std::string& target, const std::string& extra_headers = {},
                    int timeout_ms = 5000);
// A TCP connection to 127.0.0.1:`port` (with SO_RCVBUF `receive_buffer` if > 0), -1 if refused.
int rawConnect(int port, int receive_buffer = 0);
void sendAll(int fd, const std::string& bytes);
// true when the server closed `fd` (EOF or reset) within `ms`, whatever it sent before.
bool closedByServer(int fd, int ms);
// The status code of an HTTP response, 0 if none.
int httpStatus(const std::string& response);
std::string httpBody(const std::string& response);

} // namespace handd::testing
