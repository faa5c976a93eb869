// handd-web's HTTP side: the page, three.js, and what it refuses.
#include <chrono>
#include <fstream>
#include <sstream>

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/integration/daemon_process.hpp"
#include "tests/web/gateway_process.hpp"

namespace handd::testing {
namespace {

std::string fileText(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

class WebHttp : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        daemon_ = new DaemonProcess();
        gateway_ = new GatewayProcess(daemon_->tcp());
    }
    static void TearDownTestSuite() {
        delete gateway_;
        delete daemon_;
    }
    static DaemonProcess* daemon_;
    static GatewayProcess* gateway_;
};
DaemonProcess* WebHttp::daemon_ = nullptr;
GatewayProcess* WebHttp::gateway_ = nullptr;

TEST_F(WebHttp, ServesThePageAtTheRoot) {
    const auto r = httpGet(gateway_->port(), "/");
    EXPECT_EQ(httpStatus(r), 200) << r.substr(0, 200);
    EXPECT_NE(r.find("Content-Type: text/html"), std::string::npos);
    EXPECT_EQ(httpBody(r), fileText(HANDD_SOURCE_DIR "/clients/web/page/index.html"));
    const auto js = httpGet(gateway_->port(), "/js/app.js");
    EXPECT_EQ(httpStatus(js), 200);
    EXPECT_NE(js.find("Content-Type: text/javascript"), std::string::npos);
    EXPECT_EQ(httpBody(js), fileText(HANDD_SOURCE_DIR "/clients/web/page/js/app.js"));
}

TEST_F(WebHttp, ServesThreeJsFromItsFolder) {
    // Through the build/ symbolic link the page and OrbitControls both import.
    const auto r = httpGet(gateway_->port(), "/three/build/three.module.js", {}, 10000);
    ASSERT_EQ(httpStatus(r), 200);
    EXPECT_EQ(httpBody(r), fileText(HANDD_THREE_DIR "/three.module.js"));
    const auto orbit =
        httpGet(gateway_->port(), "/three/examples/jsm/controls/OrbitControls.js", {}, 10000);
    EXPECT_EQ(httpStatus(orbit), 200);
    EXPECT_NE(httpBody(orbit).find("OrbitControls"), std::string::npos);
}

TEST_F(WebHttp, UnknownFilesAre404) {
    EXPECT_EQ(httpStatus(httpGet(gateway_->port(), "/no-such-file.js")), 404);
    EXPECT_EQ(httpStatus(httpGet(gateway_->port(), "/three/no-such-file.js")), 404);
    EXPECT_EQ(httpStatus(httpGet(gateway_->port(), "/js")), 404); // a folder
}

TEST_F(WebHttp, TraversalIsRefused) {
    for (const char* target : {"/../../../../etc/passwd", "/three/../../../../etc/passwd",
                               "/js/../../server.cpp", "/./index.html", "//etc/passwd"}) {
        const auto r = httpGet(gateway_->port(), target);
        EXPECT_EQ(httpStatus(r), 403) << target;
        EXPECT_EQ(r.find("root:"), std::string::npos) << target;
    }
    for (const char* target : {"/%2e%2e/%2e%2e/etc/passwd", "/js\\..\\..\\x", "relative"}) {
        EXPECT_EQ(httpStatus(httpGet(gateway_->port(), target)), 400) << target;
    }
}

TEST_F(WebHttp, OversizedHeadersAndTargetsAreRefused) {
    const std::string big = "X-Big: " + std::string(16 * 1024, 'a') + "\r\n";
    EXPECT_EQ(httpStatus(httpGet(gateway_->port(), "/", big)), 431);
    EXPECT_EQ(httpStatus(httpGet(gateway_->port(), "/" + std::string(2000, 'a'))), 400);
    // And it keeps serving.
    EXPECT_EQ(httpStatus(httpGet(gateway_->port(), "/")), 200);
    EXPECT_NE(gateway_->log().find("header too large"), std::string::npos) << gateway_->log();
}

TEST_F(WebHttp, AWebSocketWithoutTheFoxgloveSubprotocolIsRefused) {
    const std::string upgrade = "Upgrade: websocket\r\nConnection: Upgrade\r\n"
                                "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                                "Sec-WebSocket-Version: 13\r\n";
    // httpGet adds "Connection: close" after these; Beast takes the first Connection header.
    EXPECT_EQ(httpStatus(httpGet(gateway_->port(), "/", upgrade)), 400);
}

TEST_F(WebHttp, AMethodNotAllowedSaysWhichAre) {
    for (const char* method : {"OPTIONS", "POST", "PUT", "DELETE"}) {
        const auto r = httpExchange(gateway_->port(), std::string(method) +
                                                          " / HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                                                          "Content-Length: 0\r\n\r\n");
        EXPECT_EQ(httpStatus(r), 405) << method;
        EXPECT_NE(r.find("\r\nAllow: GET, HEAD\r\n"), std::string::npos) << method << ": " << r;
    }
}

TEST_F(WebHttp, TheFaviconIsNoContentAndNotLogged) {
    const auto r = httpGet(gateway_->port(), "/favicon.ico");
    EXPECT_EQ(httpStatus(r), 204) << r;
    EXPECT_EQ(httpBody(r), "");
    EXPECT_EQ(gateway_->log().find("favicon"), std::string::npos) << gateway_->log();
    // The page names none, so a browser need not ask.
    for (const char* page : {"/clients/web/page/index.html", "/clients/web/page/login.html"})
        EXPECT_NE(fileText(std::string(HANDD_SOURCE_DIR) + page)
                      .find("<link rel=\"icon\" href=\"data:,\">"),
                  std::string::npos)
            << page;
}

} // namespace
} // namespace handd::testing
