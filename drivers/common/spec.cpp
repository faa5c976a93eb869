// Spec-string parsing: split, reject what the driver did not declare, fill the defaults.
#include "drivers/common/spec.hpp"

#include <algorithm>
#include <charconv>
#include <sstream>

namespace handd::drivers {
namespace {

std::string joinNames(std::span<const SpecKey> keys) {
    std::string out;
    for (const SpecKey& k : keys)
        out += (out.empty() ? "" : ", ") + k.name;
    return out;
}

std::string expected(const SpecKey& key) {
    std::string out;
    if (key.type == SpecKey::Type::Choice) {
        for (const std::string& c : key.choices)
            out += (out.empty() ? "" : "|") + c;
        return out;
    }
    if (key.type == SpecKey::Type::Text)
        return "a text";
    if (key.type == SpecKey::Type::UsbPort)
        return "bus-ports, e.g. 1-2.3";
    if (key.type == SpecKey::Type::Number)
        return "a number " + std::to_string(key.min) + ".." + std::to_string(key.max);
    if (key.allowed.empty())
        return "an integer " + std::to_string(key.min) + ".." + std::to_string(key.max);
    for (long v : key.allowed)
        out += (out.empty() ? "" : "|") + std::to_string(v);
    return out;
}

bool parseLong(std::string_view text, long& out) {
    const char* end = text.data() + text.size();
    auto [ptr, ec] = std::from_chars(text.data(), end, out);
    return ec == std::errc() && ptr == end && !text.empty();
}

bool parseDouble(std::string_view text, double& out) {
    const char* end = text.data() + text.size();
    auto [ptr, ec] = std::from_chars(text.data(), end, out);
    return ec == std::errc() && ptr == end && !text.empty();
}

bool valueOk(const SpecKey& key, std::string_view value) {
    if (key.type == SpecKey::Type::Text)
        return !value.empty();
    if (key.type == SpecKey::Type::UsbPort)
        return isUsbPortPath(value);
    if (key.type == SpecKey::Type::Number) {
        double v = 0.0;
        return parseDouble(value, v) && v >= static_cast<double>(key.min) &&
               v <= static_cast<double>(key.max);
    }
    if (key.type == SpecKey::Type::Choice)
        return std::find(key.choices.begin(), key.choices.end(), value) != key.choices.end();
    long v = 0;
    if (!parseLong(value, v))
        return false;
    if (!key.allowed.empty())
        return std::find(key.allowed.begin(), key.allowed.end(), v) != key.allowed.end();
    return v >= key.min && v <= key.max;
}

const SpecKey* findKey(std::span<const SpecKey> keys, std::string_view name) {
    for (const SpecKey& k : keys)
        if (k.name == name)
            return &k;
    return nullptr;
}

// Splits "k=v&k=v" into the parsed spec, checking each pair against the declared keys.
void parseQuery(std::string_view query, std::span<const SpecKey> keys, ParsedSpec& out) {
    while (!query.empty()) {
        const auto amp = query.find('&');
        const std::string_view pair = query.substr(0, amp);
        query = amp == std::string_view::npos ? std::string_view{} : query.substr(amp + 1);
        const auto eq = pair.find('=');
        const std::string name(pair.substr(0, eq));
        if (name.empty())
            throw SpecError(out.text, "",
                            "empty key (expected key=value, keys: " + joinNames(keys) + ")");
        const SpecKey* key = findKey(keys, name);
        if (!key)
            throw SpecError(out.text, name,
                            "unknown key \"" + name + "\" (keys: " + joinNames(keys) + ")");
        if (eq == std::string_view::npos)
            throw SpecError(out.text, name,
                            "key \"" + name + "\" has no value (expected " + name + "=" +
                                expected(*key) + ")");
        if (out.given[name])
            throw SpecError(out.text, name, "key \"" + name + "\" given twice");
        const std::string_view value = pair.substr(eq + 1);
        if (!valueOk(*key, value))
            throw SpecError(out.text, name,
                            "key \"" + name + "\": expected " + expected(*key) + ", got \"" +
                                std::string(value) + "\"");
        out.values[name] = std::string(value);
        out.given[name] = true;
    }
}

void fillDefaults(std::span<const SpecKey> keys, ParsedSpec& out) {
    for (const SpecKey& k : keys) {
        out.values[k.name] = k.default_value;
        out.given[k.name] = false;
    }
}

} // namespace

SpecError::SpecError(std::string spec, std::string key, const std::string& message)
    : std::invalid_argument("spec \"" + spec + "\": " + message)
    , spec_(std::move(spec))
    , key_(std::move(key)) {}

SpecKey integerKey(std::string name, long min, long max, long default_value, std::string help) {
    SpecKey k;
    k.name = std::move(name);
    k.min = min;
    k.max = max;
    k.default_value = std::to_string(default_value);
    k.help = std::move(help);
    return k;
}

SpecKey integerSetKey(std::string name, std::vector<long> allowed, long default_value,
                      std::string help) {
    SpecKey k = integerKey(std::move(name), 0, 0, default_value, std::move(help));
    k.allowed = std::move(allowed);
    return k;
}

SpecKey numberKey(std::string name, long min, long max, double default_value, std::string help) {
    SpecKey k = integerKey(std::move(name), min, max, 0, std::move(help));
    k.type = SpecKey::Type::Number;
    std::ostringstream text;
    text << default_value;
    k.default_value = text.str();
    return k;
}

SpecKey choiceKey(std::string name, std::vector<std::string> choices, std::string default_value,
                  std::string help) {
    SpecKey k;
    k.name = std::move(name);
    k.type = SpecKey::Type::Choice;
    k.choices = std::move(choices);
    k.default_value = std::move(default_value);
    k.help = std::move(help);
    return k;
}

SpecKey textKey(std::string name, std::string help) {
    SpecKey k;
    k.name = std::move(name);
    k.type = SpecKey::Type::Text;
    k.help = std::move(help);
    return k;
}

SpecKey usbPortKey(std::string name, std::string help) {
    SpecKey k = textKey(std::move(name), std::move(help));
    k.type = SpecKey::Type::UsbPort;
    return k;
}

bool isUsbPortPath(std::string_view text) {
    // One number of 1..255 as libusb's port path prints it (std::to_string of a byte).
    const auto number = [](std::string_view n) {
        long v = 0;
        return !n.empty() && n[0] != '0' && n[0] != '+' && n[0] != '-' && parseLong(n, v) &&
               v >= 1 && v <= 255;
    };
    const auto dash = text.find('-');
    if (dash == std::string_view::npos || !number(text.substr(0, dash)))
        return false;
    std::string_view ports = text.substr(dash + 1);
    for (int count = 1; count <= 7; ++count) {
        const auto dot = ports.find('.');
        if (!number(ports.substr(0, dot)))
            return false;
        if (dot == std::string_view::npos)
            return true;
        ports = ports.substr(dot + 1);
    }
    return false;
}

SpecKey baudKey(long default_value) {
    return integerSetKey("baud", {1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200, 230400},
                         default_value, "serial port speed");
}

long ParsedSpec::integer(std::string_view key) const {
    long v = 0;
    const auto it = values.find(key);
    if (it == values.end() || !parseLong(it->second, v))
        throw std::logic_error("spec key not declared as an integer: " + std::string(key));
    return v;
}

double ParsedSpec::number(std::string_view key) const {
    double v = 0.0;
    const auto it = values.find(key);
    if (it == values.end() || !parseDouble(it->second, v))
        throw std::logic_error("spec key not declared as a number: " + std::string(key));
    return v;
}

const std::string& ParsedSpec::choice(std::string_view key) const {
    const auto it = values.find(key);
    if (it == values.end())
        throw std::logic_error("spec key not declared: " + std::string(key));
    return it->second;
}

ParsedSpec parseSpec(std::string_view spec, std::string_view kind, std::span<const SpecKey> keys,
                     SpecPath path) {
    ParsedSpec out;
    out.text = std::string(spec);
    const auto question = spec.find('?');
    const std::string_view head = spec.substr(0, question);
    const auto colon = head.find(':');
    if (head.substr(0, colon) != kind) {
        const std::string form = path == SpecPath::Required ? std::string(kind) + ":PATH"
                                 : path == SpecPath::None   ? std::string(kind) + "[?key=value&...]"
                                                            : std::string(kind) + "[:NAME]";
        throw SpecError(out.text, "", "expected a \"" + form + "\" spec");
    }
    out.kind = std::string(kind);
    if (colon != std::string_view::npos)
        out.path = std::string(head.substr(colon + 1));
    if (path == SpecPath::None && colon != std::string_view::npos)
        throw SpecError(out.text, "",
                        "\"" + out.kind +
                            "\" takes no path: the device is found by its USB ids (expected \"" +
                            out.kind + "[?key=value&...]\")");
    if (path == SpecPath::Required && out.path.empty())
        throw SpecError(out.text, "", "expected a device path after \"" + out.kind + ":\"");
    fillDefaults(keys, out);
    if (question != std::string_view::npos)
        parseQuery(spec.substr(question + 1), keys, out);
    return out;
}

std::string describeKeys(std::span<const SpecKey> keys) {
    std::string out;
    for (const SpecKey& k : keys)
        out += "  " + k.name + "=" + expected(k) +
               (k.default_value.empty() ? "" : " (default " + k.default_value + ")") + ": " +
               k.help + "\n";
    return out;
}

} // namespace handd::drivers
