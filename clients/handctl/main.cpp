// handctl: ask a running handd for its status, load a scene, set a parameter, reset contacts,
// calibrate the glove.
#include <cstdlib>
#include <iostream>

#include <sys/stat.h>

#include <CLI/CLI.hpp>
#include <google/protobuf/util/json_util.h>

#include "clients/flags/command_line.hpp"
#include "clients/flags/connection_flags.hpp"
#include "clients/handctl/calibrate.hpp"
#include "config/parameters.hpp"
#include "config/scene_file.hpp"
#include "handd/client.hpp"
#include "handd/endpoint.hpp"
#include "wire/enum_name.hpp"

namespace {

using namespace handd;

std::string json(const google::protobuf::Message& m) {
    google::protobuf::util::JsonPrintOptions o;
    o.always_print_primitive_fields = true;
    std::string out;
    (void)google::protobuf::util::MessageToJsonString(m, &out, o);
    return out;
}

void printDevice(const v1::DeviceStatus& d) {
    const bool glove = d.role() == v1::DEVICE_ROLE_GLOVE;
    std::cout << "  " << (glove ? "glove  " : "tracker") << ' ' << d.spec()
              << (d.connected() ? " connected" : " not connected") << " ("
              << wire::enumWord(v1::DeviceState_Name(d.state()), "DEVICE_STATE_", true);
    if (glove && d.handedness() != v1::HAND_SIDE_UNSPECIFIED)
        std::cout << ", " << (d.handedness() == v1::HAND_SIDE_LEFT ? "left" : "right") << " hand";
    std::cout << "), " << d.sample_rate_hz() << " Hz, " << d.samples() << " samples, " << d.errors()
              << " errors, " << d.resyncs() << " resyncs, " << d.reconnects()
              << " reconnects, stale after " << d.stale_after_ns() / 1'000'000 << " ms\n";
    if (!d.last_error().empty())
        std::cout << "          last error: " << d.last_error() << '\n';
}

void printStatus(const v1::Status& s) {
    std::cout << "daemon " << s.daemon_version() << '\n';
    for (const auto& d : s.devices())
        printDevice(d);
    const auto& l = s.loop();
    std::cout << "  loop    " << l.measured_rate_hz() << " / " << l.tick_rate_hz()
              << " Hz, jitter mean " << l.jitter_mean_us() << " us p99 " << l.jitter_p99_us()
              << " us max " << l.jitter_max_us() << " us, " << l.overruns() << " missed ticks\n";
    const auto& v = s.server();
    std::cout << "  server  " << v.clients() << " clients, " << v.frames_sent() << " frames sent, "
              << v.frames_dropped() << " dropped, " << v.frames_conflated() << " conflated, "
              << v.control_refused() << " refused, writes " << v.write_path() << " ("
              << v.writes_deferred() << " deferred)";
    for (const auto& [reason, n] : v.disconnects())
        std::cout << ", " << reason << " " << n;
    std::cout << '\n';
    std::cout << "  params ";
    for (const auto& spec : config::parameters())
        std::cout << ' ' << spec.name << '=' << config::valueText(spec, s.params());
    std::cout << '\n';
}

// The token from --token-file, else $HANDD_TOKEN, else --token (which ps shows to everyone).
std::string chooseToken(const std::string& token_file, const std::string& token_flag) {
    if (!token_file.empty()) {
        struct stat st {};
        if (::stat(token_file.c_str(), &st) == 0 && (st.st_mode & 077) != 0)
            std::cerr << "handctl: warning: " << token_file
                      << " is readable by others; chmod 600 it\n";
        // The library's rule, as for --read-token-file: blanks around the line removed, an
        // empty line refused (not sent as no token).
        return client::readTokenFile(token_file);
    }
    if (const char* env = std::getenv("HANDD_TOKEN"); env && *env)
        return env;
    if (!token_flag.empty())
        std::cerr << "handctl: warning: --token is visible to every user in ps; use "
                     "--token-file or HANDD_TOKEN\n";
    return token_flag;
}

// The daemon reads at most 64 KiB from a peer until one of its Controls is authorised; a
// larger command (a big scene) goes after a status request has authorised the session.
constexpr std::size_t kUnauthorisedMessageBytes = 60 * 1024;

// What the command line asks for: the options, and which subcommand was given.
struct Args {
    std::string connect, token, token_file, tls_ca, tls_cert, tls_key, read_token_file;
    bool as_json = false;
    std::string scene_file;
    double default_mu = 0.0; // with --default-mu; else the daemon's mu_max, asked before the load
    CLI::Option* default_mu_opt = nullptr;
    std::string key, value;
    std::optional<int> object_id;
    handctl::CalibrateArgs calibrate_args;
    CLI::App* status = nullptr;
    CLI::App* load = nullptr;
    CLI::App* set = nullptr;
    CLI::App* params = nullptr;
    CLI::App* reset = nullptr;
    CLI::App* calibrate = nullptr;
};

void defineCommands(CLI::App& app, Args& a) {
    handd::client_flags::addConnectionFlags(
        app, {a.connect, a.tls_cert, a.tls_key, a.tls_ca, a.read_token_file},
        "the daemon's Unix socket, or tcp://127.0.0.1:7464 with --token",
        "the auth token also serves");
    app.add_option("--token", a.token,
                   "auth token (needed over TCP); visible in ps: prefer --token-file or "
                   "HANDD_TOKEN");
    app.add_option("--token-file", a.token_file, "file whose first line is the auth token");
    app.add_flag("--json", a.as_json, "print the reply as canonical JSON");
    a.status = app.add_subcommand("status", "devices, rates, jitter, clients, drops");
    auto* scene = app.add_subcommand("scene", "scene commands");
    a.load = scene->add_subcommand("load", "replace the scene with a TOML scene file");
    a.load->add_option("FILE", a.scene_file, "scene TOML ([[object]] tables)")->required();
    a.default_mu_opt = a.load->add_option(
        "--default-mu", a.default_mu,
        "mu_max of objects without one (default: the daemon's running [model] mu_max, as when "
        "it loads the file itself)");
    scene->require_subcommand(1);
    a.set = app.add_subcommand("set", "set a model parameter (handctl params lists them)");
    a.set->add_option("KEY", a.key, config::parameterNames())->required();
    a.set->add_option("VALUE", a.value, "number, or the mode/weighting name")->required();
    a.set->add_option("--object", a.object_id, "mu_max of this object id only");
    a.params = app.add_subcommand("params", "list the parameters: default, range, meaning");
    a.reset = app.add_subcommand("reset", "drop every contact and grasp");
    a.calibrate = app.add_subcommand(
        "calibrate", "calibrate the glove: flat hand, fist, thumb out; write the calibration file");
    a.calibrate->add_option("--out", a.calibrate_args.out,
                            "calibration file to write, a regular file or a new path (a "
                            "symlink's target is replaced); default " +
                                handctl::defaultCalibrationPath() +
                                " for the guide, none with --pose");
    a.calibrate->add_option("--pose", a.calibrate_args.pose,
                            "one step only: flat, fist, thumb-out or defaults (no prompts)");
    a.calibrate
        ->add_option("--hand", a.calibrate_args.hand,
                     "the hand whose glove: 0 (default) or, with two hands, 1")
        ->check(client_flags::integerIn(0, 1));
    app.require_subcommand(1);
}

// mu_max's row of the parameter table: --default-mu's range and the default a load is
// checked with before the daemon's own is known.
const config::ParameterSpec& muSpec() {
    return *config::findParameter("mu_max");
}

// The Control the subcommand sends (calibrate sends its own); throws on a bad scene file or
// parameter. A scene load without --default-mu is read here with the table's default, so that
// a bad file is refused before anything is sent; send() reads it again with the daemon's.
v1::Control controlFor(const Args& a) {
    v1::Control control;
    control.set_auth_token(a.token);
    if (*a.status) {
        control.mutable_status();
    } else if (*a.load) {
        const config::ParameterSpec& mu = muSpec();
        const bool given = a.default_mu_opt->count() > 0;
        // The flag is blamed for its own value, not the objects of the file that took it.
        if (given && !(a.default_mu >= mu.min && a.default_mu <= mu.max))
            throw std::invalid_argument("--default-mu: expected " + config::expectation(mu) +
                                        ", got " + a.default_mu_opt->as<std::string>());
        config::loadSceneFile(a.scene_file, given ? a.default_mu : config::defaultNumber(mu),
                              *control.mutable_load_scene());
    } else if (*a.set)
        *control.mutable_set_parameter() = config::parseParameter(a.key, a.value, a.object_id);
    else if (*a.reset)
        control.mutable_reset_contacts();
    return control;
}

// Connects, sends the control (after a status request has authorised the session when it is
// larger than an unauthorised peer may send) and prints the reply; the exit status.
int send(Args& a, const v1::Control& control) {
    client::Options options;
    options.client_name = "handctl";
    options.subscription.set_no_frames(true);
    options.tls_ca_file = a.tls_ca;
    options.tls_cert_file = a.tls_cert;
    options.tls_key_file = a.tls_key;
    options.auth_token = a.token; // also the read token, unless one is given
    if (!a.read_token_file.empty())
        options.read_token = client::readTokenFile(a.read_token_file);
    client::Client c;
    // Control is authorised for same-user Unix-socket peers without a token, so that is
    // where handctl goes unless it has a token for TCP.
    if (a.connect.empty() && a.token.empty())
        a.connect = client::defaultUnixEndpoint();
    c.connect(a.connect, options);
    if (*a.calibrate) {
        a.calibrate_args.token = a.token;
        return handctl::runCalibrate(c, a.calibrate_args, std::cin, std::cout, std::cerr);
    }
    // Objects without mu_max take the daemon's running [model] mu_max, as they do when it
    // loads the file itself (--scene, a reload): its status has it.
    const bool daemon_mu = *a.load && a.default_mu_opt->count() == 0;
    v1::Control to_send = control;
    if (daemon_mu || control.ByteSizeLong() > kUnauthorisedMessageBytes) {
        v1::Control first;
        first.set_auth_token(a.token);
        first.mutable_status();
        const auto authorised = c.control(first);
        if (!authorised.ok()) {
            std::cerr << "handctl: " << authorised.message() << '\n';
            return 2;
        }
        // A status without its parameters (none of this tree's daemons sends one) leaves the
        // table's default, which the file was already read with.
        if (daemon_mu && authorised.status().has_params()) {
            to_send.clear_load_scene();
            config::loadSceneFile(a.scene_file, authorised.status().params().mu_max(),
                                  *to_send.mutable_load_scene());
        }
    }
    const auto reply = c.control(to_send);
    if (a.as_json)
        std::cout << json(reply) << '\n';
    else if (!reply.ok())
        std::cerr << "handctl: " << reply.message() << '\n';
    else if (*a.status)
        printStatus(reply.status());
    else
        std::cout << (reply.message().empty() ? "ok" : reply.message()) << '\n';
    return reply.ok() ? 0 : 2;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"handctl: control a running handd"};
    client_flags::addVersionFlag(app, "handctl");
    Args a;
    defineCommands(app, a);
    if (const auto exit = client_flags::parseCommandLine(app, argc, argv, "handctl"))
        return *exit;
    if (*a.params) {
        std::cout << config::markdownTable();
        return 0;
    }
    v1::Control control;
    try {
        a.token = chooseToken(a.token_file, a.token);
        control = controlFor(a);
    } catch (const std::exception& e) {
        // A bad scene file or parameter is a usage error, like a bad flag.
        std::cerr << "handctl: " << e.what() << '\n';
        return 2;
    }
    try {
        return send(a, control);
    } catch (const std::exception& e) {
        std::cerr << "handctl: " << e.what() << '\n';
        return 1;
    }
}
