// handd-web over TLS with a viewer token: certificates checked by its clients, plain HTTP on
// its TLS port refused, the sign-in that trades the token for a session cookie, the token kept
// out of its log, hostile TLS input, handd reached over tls:// with the read token, and the
// start-up errors.
#include <vector>

#include <sys/resource.h>
#include <unistd.h>

#include "tests/web/tls_fixture.hpp"
#include "tests/web/web_fixture.hpp"

namespace handd::testing {
namespace {

void expectTlsFrames(WsClient& viewer, int count, const GatewayProcess& gateway) {
    for (int i = 0; i < count; ++i) {
        MessageData d;
        ASSERT_TRUE(nextData(viewer, 1, d)) << "frame " << i << ": " << gateway.log();
        ASSERT_FALSE(d.payload.empty());
    }
}

// What the WebSocket handshake threw, "" when it connected.
std::string wsRefusal(int port, const Link& link) {
    try {
        WsClient c(port, {"foxglove.websocket.v1"}, "/", link);
        return "";
    } catch (const std::exception& e) {
        return e.what();
    }
}

std::string tlsRefusal(int port, const Link& link) {
    try {
        exchange(port, "GET / HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n", link);
        return "";
    } catch (const std::exception& e) {
        return e.what();
    }
}

// One test for the certificates, the sign-in and the log (CTest runs each test in its own
// process, the suite's set-up included): a client with the wrong CA or name is refused, the
// right one gets frames; plain HTTP is told to use HTTPS; without a session it is 401, the
// token buys a cookie, and it never reaches the log.
TEST_F(WebTls, CertificatesAreCheckedTheTokenBuysASessionAndNeverReachesTheLog) {
    Link other = trusted();
    other.ca_file = pki_->other_ca;
    EXPECT_NE(tlsRefusal(gateway_->port(), other).find("certificate verify failed"),
              std::string::npos);
    // The certificate names localhost, not the address.
    Link by_address = trusted();
    by_address.server_name = "127.0.0.1";
    EXPECT_NE(tlsRefusal(gateway_->port(), by_address).find("certificate verify failed"),
              std::string::npos);
    EXPECT_EQ(tlsRefusal(gateway_->port(), trusted()), "");

    WsClient viewer(gateway_->port(), {"foxglove.websocket.v1"}, "/", signedIn(gateway_->port()));
    EXPECT_EQ(viewer.protocol(), "foxglove.websocket.v1");
    viewer.sendText(subscribeJson({{1, kFrameChannel, 0}}));
    expectTlsFrames(viewer, 20, *gateway_);
    EXPECT_NE(gateway_->log().find("TLS handshake failed"), std::string::npos) << gateway_->log();
    // The HTTP bounds hold over TLS: a header beyond 8 KiB is 431 before any sign-in.
    const std::string big = exchange(
        gateway_->port(),
        "GET / HTTP/1.1\r\nHost: localhost\r\nX-Big: " + std::string(10000, 'a') + "\r\n\r\n",
        trusted());
    EXPECT_EQ(httpStatus(big), 431) << big.substr(0, 200);
    // Plain HTTP on the TLS port is told, in plain HTTP, to use HTTPS.
    const std::string r = httpGet(gateway_->port(), "/");
    EXPECT_EQ(httpStatus(r), 400) << r;
    EXPECT_NE(httpBody(r).find("speaks HTTPS"), std::string::npos) << r;

    // Without a session: the sign-in form, 401.
    const int port = gateway_->port();
    const std::string page =
        exchange(port, "GET / HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n", trusted());
    EXPECT_EQ(httpStatus(page), 401) << page;
    EXPECT_NE(page.find("action=\"/session\""), std::string::npos) << page;
    EXPECT_EQ(page.find("three"), std::string::npos) << "the page itself, not the form";
    // Nor a file of the page, nor the WebSocket, with no cookie or a made-up one.
    EXPECT_EQ(httpStatus(exchange(port,
                                  "GET /js/app.js HTTP/1.1\r\nHost: localhost\r\nConnection: "
                                  "close\r\n\r\n",
                                  trusted())),
              401);
    EXPECT_NE(wsRefusal(port, trusted()), "");
    Link forged = trusted();
    forged.cookie = "handd_session=00112233445566778899aabbccddeeff";
    EXPECT_NE(wsRefusal(port, forged), "");
    const std::string upgrade = exchange(
        port,
        "GET / HTTP/1.1\r\nHost: localhost\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
        "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
        "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n",
        trusted(), 2000);
    EXPECT_EQ(httpStatus(upgrade), 401) << upgrade;

    // A wrong token: 403, no cookie.
    const std::string wrong = signIn(port, "not-the-token", trusted());
    EXPECT_EQ(httpStatus(wrong), 403) << wrong;
    EXPECT_EQ(wrong.find("Set-Cookie"), std::string::npos);
    // The right one: a session cookie, kept from scripts and other sites, sent over TLS only.
    const std::string right = signIn(port, kViewerToken, trusted());
    EXPECT_EQ(httpStatus(right), 303) << right;
    for (const char* attribute : {"HttpOnly", "SameSite=Strict", "Secure", "Max-Age=43200"})
        EXPECT_NE(right.find(attribute), std::string::npos) << attribute << ": " << right;
    const Link in = signedIn(port);
    const std::string index = exchange(port,
                                       "GET / HTTP/1.1\r\nHost: localhost\r\nCookie: " + in.cookie +
                                           "\r\nConnection: close\r\n\r\n",
                                       trusted());
    EXPECT_EQ(httpStatus(index), 200) << index;
    EXPECT_NE(index.find("/js/app.js"), std::string::npos);
    WsClient cookied(port, {"foxglove.websocket.v1"}, "/", in);
    cookied.sendText(subscribeJson({{1, kFrameChannel, 0}}));
    expectTlsFrames(cookied, 5, *gateway_);
    EXPECT_NE(gateway_->log().find("viewer token refused"), std::string::npos);

    // Wrong tokens are limited per address: 127.0.0.3 is held back (429 with Retry-After)
    // after 5, the right token too, while 127.0.0.4 still signs in (so do the sign-ins
    // from 127.0.0.1 below, which had two wrong ones of its own).
    Link from3 = trusted();
    from3.source = "127.0.0.3";
    for (int i = 0; i < 5; ++i)
        EXPECT_EQ(httpStatus(signIn(port, "guess" + std::to_string(i), from3)), 403) << i;
    const std::string limited = signIn(port, kViewerToken, from3);
    EXPECT_EQ(httpStatus(limited), 429) << limited;
    EXPECT_NE(limited.find("Retry-After: 10"), std::string::npos) << limited;
    Link from4 = trusted();
    from4.source = "127.0.0.4";
    EXPECT_EQ(httpStatus(signIn(port, kViewerToken, from4)), 303);

    // The token never reaches the log.
    // Where a careless viewer might put it: a URL, a header, a wrong form field, the form.
    const std::string token = kViewerToken;
    (void)exchange(
        port, "GET /?token=" + token + " HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n",
        trusted());
    (void)exchange(port,
                   "GET /" + token + " HTTP/1.1\r\nHost: localhost\r\nAuthorization: Bearer " +
                       token + "\r\nConnection: close\r\n\r\n",
                   trusted());
    (void)signIn(port, token + "x", trusted());
    const Link again = signedIn(port);
    // Signed in, a file that is not there: its target is logged, unless it holds the token.
    (void)exchange(port,
                   "GET /" + token + ".js HTTP/1.1\r\nHost: localhost\r\nCookie: " + again.cookie +
                       "\r\nConnection: close\r\n\r\n",
                   trusted());
    // And over plain HTTP on the TLS port.
    (void)httpGet(port, "/?token=" + token);
    const std::string log = gateway_->log();
    EXPECT_NE(log.find("viewer signed in"), std::string::npos) << log;
    EXPECT_NE(log.find("HTTP 404: (a target holding the viewer token"), std::string::npos) << log;
    EXPECT_EQ(log.find(token), std::string::npos) << log;
    EXPECT_EQ(log.find(token.substr(0, 16)), std::string::npos) << log;
}

TEST_F(WebTls, HostileTlsInputLeavesAHealthyViewerItsFrames) {
    rlimit limit{};
    getrlimit(RLIMIT_NOFILE, &limit);
    if (limit.rlim_cur < 1024 && limit.rlim_max >= 1024) {
        limit.rlim_cur = 1024;
        setrlimit(RLIMIT_NOFILE, &limit);
    }
    const int port = gateway_->port();
    WsClient viewer(port, {"foxglove.websocket.v1"}, "/", signedIn(port));
    viewer.sendText(subscribeJson({{1, kFrameChannel, 0}}));
    expectTlsFrames(viewer, 5, *gateway_);

    // Garbage where the ClientHello goes: a TLS record type, then nonsense.
    const int garbage = rawConnect(port);
    sendAll(garbage, std::string("\x16\x03\x01\x00\x05garbage-and-more", 22));
    // A handshake that stops halfway: half a real ClientHello, then silence.
    const std::string hello = clientHello();
    ASSERT_GT(hello.size(), 100u);
    const int half = rawConnect(port);
    sendAll(half, hello.substr(0, hello.size() / 2));
    // TLS sockets that never start a handshake: 12, so that with the two above and the
    // handshake below this test, one peer, stays within its 16 handshakes in progress (more
    // would be closed at accept, the test's own handshake among them); a flood from another
    // peer is AnotherUsersFloodOfSilentHandshakesLocksNoViewerOut's.
    std::vector<int> idle;
    for (int i = 0; i < 12; ++i)
        idle.push_back(rawConnect(port));
    for (const int fd : idle)
        ASSERT_GE(fd, 0);
    // Bytes that are not TLS records after a real handshake.
    EXPECT_TRUE(garbageAfterHandshake(port, trusted(), std::string(64, '\x17')));
    expectTlsFrames(viewer, 20, *gateway_);

    EXPECT_TRUE(closedByServer(garbage, 10000));
    // The handshake deadline (1 s here) frees the half-open and the idle ones: no slot held
    // forever.
    EXPECT_TRUE(closedByServer(half, 20000));
    for (const int fd : {idle.front(), idle[6], idle.back()})
        EXPECT_TRUE(closedByServer(fd, 20000));
    ::close(garbage);
    ::close(half);
    for (const int fd : idle)
        ::close(fd);
    EXPECT_NE(gateway_->log().find("TLS handshake timed out"), std::string::npos)
        << gateway_->log();
    expectTlsFrames(viewer, 20, *gateway_);
    // A new viewer still gets in.
    WsClient after(port, {"foxglove.websocket.v1"}, "/", signedIn(port));
    after.sendText(subscribeJson({{1, kFrameChannel, 0}}));
    expectTlsFrames(after, 5, *gateway_);
}

// handd's tls:// listener wants the read token of every TCP client: the gateway streams from
// it with --tls-ca and --read-token-file, and without the token says why it gets nothing.
TEST_F(WebTls, ReachesHanddOverTlsWithTheReadToken) {
    const std::string endpoint = "tls://localhost:" + std::to_string(handd_tls_port_);
    GatewayProcess with(endpoint,
                        {"--tls-ca", pki_->ca, "--read-token-file", pki_->dir + "/read.token"});
    WsClient viewer(with.port());
    viewer.sendText(subscribeJson({{1, kFrameChannel, 0}}));
    for (int i = 0; i < 5; ++i) {
        MessageData d;
        ASSERT_TRUE(nextData(viewer, 1, d)) << with.log();
    }
    EXPECT_EQ(with.log().find(kReadToken), std::string::npos);

    auto waitFor = [](const GatewayProcess& g, const std::string& text) {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        while (g.log().find(text) == std::string::npos &&
               std::chrono::steady_clock::now() < deadline)
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        return g.log().find(text) != std::string::npos;
    };
    GatewayProcess without(endpoint, {"--tls-ca", pki_->ca});
    // handd's certificate names localhost, not its address: refused, and said so.
    GatewayProcess by_address(
        "tls://127.0.0.1:" + std::to_string(handd_tls_port_),
        {"--tls-ca", pki_->ca, "--read-token-file", pki_->dir + "/read.token"});
    EXPECT_TRUE(waitFor(without, "read token")) << without.log();
    EXPECT_EQ(without.log().find("handd up"), std::string::npos) << without.log();
    EXPECT_TRUE(waitFor(by_address, "certificate is refused")) << by_address.log();
    EXPECT_EQ(by_address.log().find("handd up"), std::string::npos) << by_address.log();
}

// A certificate or key the gateway cannot use stops it at start with exit status 2 and the
// file named, as handd does; so does listening beyond loopback without a viewer token.
// No daemon needed (a fixture of its own would start one): a PKI of its own.
TEST(WebTlsStart, BadCertificatesAndAnOpenListenStopItAtStart) {
    char tmpl[] = "/tmp/handd-web-start-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    const auto pki = std::make_unique<TestPki>(tmpl);
    auto run = [](const std::string& args, int& status) {
        return runCommand(
            std::string(HANDD_WEB_BIN) + " --connect unix:/nonexistent " + args + " 2>&1", status);
    };
    int status = 0;
    std::string out =
        run("--listen 127.0.0.1:0 --tls-cert " + pki->dir + "/missing.pem --tls-key " + pki->key,
            status);
    EXPECT_EQ(WEXITSTATUS(status), 2) << out;
    EXPECT_NE(out.find("--tls-cert " + pki->dir + "/missing.pem"), std::string::npos) << out;
    out = run("--listen 127.0.0.1:0 --tls-cert " + pki->cert + " --tls-key " + pki->dir +
                  "/other-ca.key",
              status);
    EXPECT_EQ(WEXITSTATUS(status), 2) << out;
    EXPECT_NE(out.find("--tls-key " + pki->dir + "/other-ca.key"), std::string::npos) << out;
    out = run("--listen 127.0.0.1:0 --tls-cert " + pki->cert, status);
    EXPECT_EQ(WEXITSTATUS(status), 2) << out;
    // Refused before it binds: nothing listens on the other addresses meanwhile.
    out = run("--listen 0.0.0.0:0", status);
    EXPECT_EQ(WEXITSTATUS(status), 2) << out;
    EXPECT_NE(out.find("needs --viewer-token-file"), std::string::npos) << out;
    std::filesystem::remove_all(pki->dir);
}

// Its token files pass handd's rules for its own (mode 0600 or stricter, at least 128 bits),
// each refusal naming the flag and the file with exit status 2; a private key others may read
// is refused too, one its group may read (ssl-cert's 0640) is not.
TEST(WebTlsStart, WeakOrOpenTokenFilesAndAnOpenKeyStopItAtStart) {
    char tmpl[] = "/tmp/handd-web-secrets-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    const auto pki = std::make_unique<TestPki>(tmpl);
    const std::string dir = pki->dir;
    auto secret = [&](const std::string& name, const std::string& text, mode_t mode) {
        const std::string path = dir + "/" + name;
        std::ofstream(path) << text;
        ::chmod(path.c_str(), mode);
        return path;
    };
    const std::string good = secret("good.token", "0123456789abcdef0123456789abcdef\n", 0600);
    const std::string word = secret("word.token", "password\n", 0600);
    const std::string world = secret("world.token", "0123456789abcdef0123456789abcdef\n", 0644);
    const std::string blank = secret("blank.token", "\n0123456789abcdef0123456789abcdef\n", 0600);
    auto run = [](const std::string& args, int& status) {
        // timeout: a gateway that took the file would serve until stopped.
        return runCommand(std::string("timeout 10 ") + HANDD_WEB_BIN +
                              " --connect unix:/nonexistent --listen 127.0.0.1:0 " + args + " 2>&1",
                          status);
    };
    int status = 0;
    std::string out = run("--viewer-token-file " + word, status);
    EXPECT_EQ(WEXITSTATUS(status), 2) << out;
    EXPECT_NE(out.find("handd-web: --viewer-token-file " + word +
                       ": a base64 token needs at least 22 characters (128 bits)"),
              std::string::npos)
        << out;
    out = run("--viewer-token-file " + world, status);
    EXPECT_EQ(WEXITSTATUS(status), 2) << out;
    EXPECT_NE(out.find("handd-web: --viewer-token-file " + world +
                       ": mode 0644 lets its group and others read it; expected 0600 or stricter"),
              std::string::npos)
        << out;
    out = run("--read-token-file " + world, status);
    EXPECT_EQ(WEXITSTATUS(status), 2) << out;
    EXPECT_NE(out.find("handd-web: --read-token-file " + world + ": mode 0644"), std::string::npos)
        << out;
    out = run("--token-file " + blank, status);
    EXPECT_EQ(WEXITSTATUS(status), 2) << out;
    EXPECT_NE(
        out.find("handd-web: --token-file " + blank + ": the first line is empty, not a token"),
        std::string::npos)
        << out;
    const std::string open_key = dir + "/open.key";
    std::filesystem::copy_file(pki->key, open_key);
    ::chmod(open_key.c_str(), 0644);
    out = run("--tls-cert " + pki->cert + " --tls-key " + open_key + " --viewer-token-file " + good,
              status);
    EXPECT_EQ(WEXITSTATUS(status), 2) << out;
    EXPECT_NE(out.find("handd-web: --tls-key " + open_key +
                       ": mode 0644 lets others read it; expected 0600, or 0640 for a group"),
              std::string::npos)
        << out;
    // Readable by its group: served.
    ::chmod(open_key.c_str(), 0640);
    {
        GatewayProcess gateway("unix:/nonexistent",
                               {"--tls-cert", pki->cert, "--tls-key", open_key,
                                "--viewer-token-file", good, "--read-token-file", good});
        EXPECT_GT(gateway.port(), 0);
    }
    std::filesystem::remove_all(dir);
}

} // namespace
} // namespace handd::testing
