// Device spec strings "kind:path?key=value&key=value", checked against the keys a driver declares.
#pragma once

#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace handd::drivers {

// A spec the driver cannot accept. what() names the spec and, where there is one, the key;
// the daemon maps it to a configuration error (exit 2).
class SpecError : public std::invalid_argument {
public:
    SpecError(std::string spec, std::string key, const std::string& message);
    const std::string& spec() const { return spec_; }
    const std::string& key() const { return key_; } // empty when no key is at fault

private:
    std::string spec_;
    std::string key_;
};

// One key a driver accepts: an integer in a range (or from a set), a number in a range, one
// of some words, a free text (a serial number) without '&', or a USB port path.
struct SpecKey {
    enum class Type { Integer, Number, Choice, Text, UsbPort };
    std::string name;
    Type type = Type::Integer;
    long min = 0; // Integer and Number
    long max = 0;
    std::vector<long> allowed;        // Integer: when not empty, the only values accepted
    std::vector<std::string> choices; // Choice
    std::string default_value;
    std::string help;
};

SpecKey integerKey(std::string name, long min, long max, long default_value, std::string help);
SpecKey integerSetKey(std::string name, std::vector<long> allowed, long default_value,
                      std::string help);
SpecKey numberKey(std::string name, long min, long max, double default_value, std::string help);
SpecKey choiceKey(std::string name, std::vector<std::string> choices, std::string default_value,
                  std::string help);
SpecKey textKey(std::string name, std::string help);
// A USB port as libusb numbers it, bus-ports: "1-2.3" is bus 1, port 3 of the hub on port 2.
// Each number 1..255 without a leading zero, 1 to 7 ports (the USB limit): the forms a
// device's path can take, which is what a given port is compared with. "" unless given.
SpecKey usbPortKey(std::string name, std::string help);
bool isUsbPortPath(std::string_view text);
// The serial baud rates termios names, for a driver's "baud" key.
SpecKey baudKey(long default_value);

// A checked spec: every declared key has a value (given or its default).
struct ParsedSpec {
    std::string text; // the whole spec as given
    std::string kind;
    std::string path;
    std::map<std::string, std::string, std::less<>> values;
    std::map<std::string, bool, std::less<>> given;

    long integer(std::string_view key) const;
    double number(std::string_view key) const;
    const std::string& choice(std::string_view key) const;
    const std::string& textValue(std::string_view key) const {
        return choice(key);
    } // "" unless given
};

// What follows "kind:": a device path (a serial port), nothing ("5dt-usb?serial=S": the device
// is found by its USB ids, a path is refused), or either ("sim" or "sim:SCENARIO").
enum class SpecPath { Required, None, Optional };

// Throws SpecError when the kind differs, the path is missing or refused, a key is unknown,
// given twice or has no value, or a value is out of its range.
ParsedSpec parseSpec(std::string_view spec, std::string_view kind, std::span<const SpecKey> keys,
                     SpecPath path = SpecPath::Required);

// "baud=2400|4800|...  (default 115200): help" lines, for --help and docs.
std::string describeKeys(std::span<const SpecKey> keys);

} // namespace handd::drivers
