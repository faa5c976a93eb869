// The page in headless Chromium (WebGL on SwiftShader), driven over the DevTools protocol, from
// the TLS gateway with a viewer token: the sign-in form, then the sphere and the hand on screen,
// and the plots moving between two screenshots.
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <stdexcept>
#include <string>
#include <thread>

#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "clients/handview/image/png_io.hpp"
#include "tests/web/tls_fixture.hpp"
#include "tests/web/web_fixture.hpp"

namespace handd::testing {
namespace {

using nlohmann::json;

class Chromium {
public:
    explicit Chromium(const std::string& dir)
        : dir_(dir) {
        const std::string log = dir + "/chromium.log";
        pid_ = fork();
        if (pid_ == 0) {
            setpgid(0, 0); // its helpers in its own group, which the destructor ends
            prctl(PR_SET_PDEATHSIG, SIGKILL);
            const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
            dup2(fd, 1);
            dup2(fd, 2);
            const std::string profile = "--user-data-dir=" + dir + "/profile";
            // The test CA is in no trust store Chromium reads (its NSS database is the
            // profile's): certificate errors are ignored, the name and chain checked by the
            // other TLS tests.
            execlp("chromium", "chromium", "--headless", "--no-sandbox", "--use-gl=swiftshader",
                   "--enable-unsafe-swiftshader", "--window-size=900,520", "--no-first-run",
                   "--ignore-certificate-errors", "--remote-debugging-port=0", profile.c_str(),
                   "about:blank", static_cast<char*>(nullptr));
            _exit(127);
        }
        // The whole line, its newline included: the log is read while Chromium writes it, and
        // a path cut short (a partial read) would name no target.
        const std::regex listening("DevTools listening on ws://127\\.0\\.0\\.1:(\\d+)(/\\S+)\n");
        for (int i = 0; i < 300 && port_ == 0; ++i) {
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
            std::ifstream in(log);
            const std::string text((std::istreambuf_iterator<char>(in)), {});
            std::smatch m;
            if (std::regex_search(text, m, listening)) {
                port_ = std::stoi(m[1]);
                path_ = m[2];
            }
        }
    }
    ~Chromium() {
        if (pid_ > 0) {
            kill(-pid_, SIGTERM);
            int status = 0;
            for (int i = 0; i < 50 && waitpid(pid_, &status, WNOHANG) == 0; ++i)
                std::this_thread::sleep_for(std::chrono::milliseconds(100));
            kill(-pid_, SIGKILL);
            waitpid(pid_, &status, 0);
        }
    }
    int port() const { return port_; }
    const std::string& path() const { return path_; }

private:
    std::string dir_, path_;
    pid_t pid_ = -1;
    int port_ = 0;
};

// One DevTools session on a page target.
class DevTools {
public:
    DevTools(int port, const std::string& path)
        : ws_(port, {}, path) {}
    json call(const std::string& method, json params = json::object(), bool on_page = true) {
        json request{{"id", ++id_}, {"method", method}, {"params", std::move(params)}};
        if (on_page && !session_.empty())
            request["sessionId"] = session_;
        ws_.sendText(request.dump());
        WsClient::Message m;
        for (int i = 0; i < 10000; ++i) {
            if (!ws_.read(m, std::chrono::seconds(30)))
                break;
            const json reply = json::parse(m.data, nullptr, false);
            if (reply.is_object() && reply.value("id", -1) == id_)
                return reply;
        }
        return {};
    }
    // Each reply's field looked up, never indexed: a reply may be an error (Runtime.evaluate
    // while the page navigates: "Execution context was destroyed"), and a const json's
    // operator[] on a key it lacks is undefined behaviour (an assert, or a crash with NDEBUG).
    // A reply that never came (call's {}) has no field either.
    static json field(const json& reply, const char* pointer) {
        return reply.is_object() ? reply.value(json::json_pointer(pointer), json()) : json();
    }
    static std::string text(const json& reply, const char* pointer) {
        const json v = field(reply, pointer);
        return v.is_string() ? v.get<std::string>() : std::string();
    }
    // Throws with the reply when the target or its session is not there.
    void open(const std::string& url) {
        const json target = call("Target.createTarget", {{"url", url}}, false);
        const std::string id = text(target, "/result/targetId");
        if (id.empty())
            throw std::runtime_error("Target.createTarget: " + target.dump());
        const json attached =
            call("Target.attachToTarget", {{"targetId", id}, {"flatten", true}}, false);
        session_ = text(attached, "/result/sessionId");
        if (session_.empty())
            throw std::runtime_error("Target.attachToTarget: " + attached.dump());
    }
    // The expression's value, -1 when it is not a number or the evaluation failed.
    double number(const std::string& expression) {
        const json r =
            call("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}});
        const json v = field(r, "/result/result/value");
        return v.is_number() ? v.get<double>() : -1.0;
    }
    view::Image screenshot(const std::string& path) {
        const json r = call("Page.captureScreenshot", {{"format", "png"}});
        const std::string b64 = text(r, "/result/data");
        std::string png;
        int bits = 0, value = 0;
        static const std::string alphabet =
            "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        for (const char c : b64) {
            const auto at = alphabet.find(c);
            if (at == std::string::npos)
                break;
            value = (value << 6) | static_cast<int>(at);
            if ((bits += 6) >= 8)
                png.push_back(static_cast<char>((value >> (bits -= 8)) & 0xff));
        }
        std::ofstream(path, std::ios::binary) << png;
        return view::readPng(path);
    }

private:
    WsClient ws_;
    std::string session_;
    int id_ = 0;
};

// Pixels of `image` in [x0, x1) x [y0, y1) that `test` accepts.
template <typename F>
int countPixels(const view::Image& image, int x0, int x1, int y0, int y1, F test) {
    int n = 0;
    for (int y = y0; y < std::min(y1, image.height); ++y)
        for (int x = x0; x < std::min(x1, image.width); ++x) {
            const std::uint8_t* p = image.at(x, y);
            n += test(p[0], p[1], p[2]) ? 1 : 0;
        }
    return n;
}

// Not built where the browser does not run (tests/web/CMakeLists.txt): a skipped test would
// still cost its suite's set-up, a daemon and a gateway.
#ifndef HANDD_WEB_NO_BROWSER
TEST_F(WebTls, ThePageOverHttpsSignsInAndShowsTheHandTheSphereAndMovingPlots) {
    const std::string dir = daemon_->dir();
    Chromium chromium(dir);
    ASSERT_NE(chromium.port(), 0) << "chromium did not start";
    const auto t0 = std::chrono::steady_clock::now();
    auto stamp = [&](const char* what) {
        std::fprintf(stderr, "%s at %.1f s\n", what,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    };
    DevTools dev(chromium.port(), chromium.path());
    dev.open(gateway_->url());
    stamp("opened");
    // The sign-in form first: the token typed in and posted, never in a URL.
    const std::string fill = std::string("document.getElementById('token') ? (document."
                                         "getElementById('token').value = '") +
                             kViewerToken + "', document.getElementById('login').submit(), 1) : 0";
    double filled = 0;
    for (int i = 0; i < 300 && filled < 1; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        filled = dev.number(fill);
    }
    ASSERT_EQ(filled, 1) << "no sign-in form; " << gateway_->log();
    const double url_has_token =
        dev.number(std::string("location.href.indexOf('") + kViewerToken + "') >= 0 ? 1 : 0");
    EXPECT_NE(url_has_token, 1);
    // Wait for frames drawn (not for a time): the page counts them.
    double applied = 0;
    for (int i = 0; i < 600 && applied < 5; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        applied = dev.number("window.handd ? window.handd.applied : 0");
    }
    ASSERT_GE(applied, 5) << "the page drew no frames; " << gateway_->log();
    // Signed in, the page is /, with no token (nor anything else) in its URL.
    EXPECT_EQ(dev.number("location.pathname === '/' && location.search === '' && "
                         "location.hash === '' ? 1 : 0"),
              1);
    stamp("drawn");
    const view::Image first = dev.screenshot(dir + "/page-1.png");
    stamp("shot 1");
    for (int i = 0; i < 600 && dev.number("window.handd.applied") < applied + 15; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    stamp("drawn 2");
    const view::Image second = dev.screenshot(dir + "/page-2.png");
    stamp("shot 2");
    std::filesystem::copy_file(dir + "/page-2.png", HANDD_WEB_SCREENSHOT,
                               std::filesystem::copy_options::overwrite_existing);
    ASSERT_GT(first.width, 700);
    const int view_right = first.width - 380; // the side panel is 380 px wide
    // The sphere: the objects' blue (0x408cd9, shaded).
    const int blue = countPixels(second, 0, view_right, 0, second.height, [](int r, int g, int b) {
        return b > 120 && b > r + 60 && b > g + 10;
    });
    EXPECT_GT(blue, 150) << "no sphere-coloured pixels";
    // The hand: the bones' skin colour (0xd9b899, shaded): red over green over blue.
    const int skin = countPixels(second, 0, view_right, 0, second.height, [](int r, int g, int b) {
        return r > 110 && r > g + 10 && g > b + 5 && r - b > 35;
    });
    EXPECT_GT(skin, 150) << "no hand-coloured pixels";
    // The plots and the timeline: drawn, and not the same between the two screenshots.
    int differ = 0;
    for (int y = 40; y < 370; ++y)
        for (int x = view_right; x < second.width; ++x)
            differ += std::memcmp(first.at(x, y), second.at(x, y), 3) != 0 ? 1 : 0;
    EXPECT_GT(differ, 100) << "the plots did not move";
    const int states =
        countPixels(second, view_right, second.width, 230, 370, [](int r, int g, int b) {
            return (r > 200 && g < 80 && b < 60) ||            // contact
                   (r > 130 && g > 140 && b > 150 && r < 160); // free
        });
    EXPECT_GT(states, 200) << "the contact-state timeline is empty";
}

// handd stopped under the page: its link indicator says so, and its devices are not shown as
// streaming (the last Status was a daemon that is gone), in a page loaded meanwhile too; handd
// back on the same socket, the page is connected again.
TEST(WebPage, ThePageSaysWhenHanddIsDown) {
    char tmpl[] = "/tmp/handd-web-page-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    const std::string dir = tmpl, socket = dir + "/handd.sock";
    auto daemon =
        std::make_unique<DaemonProcess>(std::vector<std::string>{"--listen", "unix:" + socket});
    {
        GatewayProcess gateway("unix:" + socket);
        Chromium chromium(dir);
        ASSERT_NE(chromium.port(), 0) << "chromium did not start";
        DevTools dev(chromium.port(), chromium.path());
        dev.open(gateway.url());
        const auto waitFor = [&](const std::string& condition, int seconds) {
            double ok = 0;
            for (int i = 0; i < seconds * 10 && ok != 1; ++i) {
                std::this_thread::sleep_for(std::chrono::milliseconds(100));
                ok = dev.number("(" + condition + ") ? 1 : 0");
            }
            return ok == 1;
        };
        const std::string link = "document.getElementById('link').textContent";
        const std::string devices = "document.getElementById('devices').textContent";
        ASSERT_TRUE(
            waitFor("window.handd && window.handd.applied > 0 && " + link + " === 'connected'", 60))
            << gateway.log();
        ASSERT_TRUE(waitFor(devices + ".includes('streaming')", 30)) << gateway.log();

        daemon.reset();
        EXPECT_TRUE(waitFor(link + " === 'handd down'", 20)) << gateway.log();
        EXPECT_TRUE(waitFor(devices + ".startsWith('handd is down')", 5)) << gateway.log();
        EXPECT_EQ(dev.number("document.getElementById('link').className === 'bad' ? 1 : 0"), 1);
        // A page loaded while handd is down.
        dev.number("location.reload(), 1");
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        EXPECT_TRUE(
            waitFor(link + " === 'handd down' && " + devices + ".startsWith('handd is down')", 30))
            << gateway.log();
        EXPECT_EQ(dev.number(devices + ".includes('streaming') ? 1 : 0"), 0);

        daemon =
            std::make_unique<DaemonProcess>(std::vector<std::string>{"--listen", "unix:" + socket});
        EXPECT_TRUE(waitFor(link + " === 'connected'", 20)) << gateway.log();
        EXPECT_TRUE(waitFor(devices + ".includes('streaming')", 30)) << gateway.log();
    }
    daemon.reset();
    std::error_code ignored;
    std::filesystem::remove_all(dir, ignored);
}
#endif

} // namespace
} // namespace handd::testing
