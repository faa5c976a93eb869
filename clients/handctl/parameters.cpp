// `handctl set KEY VALUE` parsing.
#include "clients/handctl/parameters.hpp"

#include <stdexcept>

namespace handd::handctl {

namespace {

double number(const std::string& key, const std::string& value) {
    std::size_t used = 0;
    double v = 0.0;
    try {
        v = std::stod(value, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != value.size() || used == 0)
        throw std::invalid_argument(key + ": expected a number, got '" + value + "'");
    return v;
}

} // namespace

v1::SetParameter parseParameter(const std::string& key, const std::string& value) {
    v1::SetParameter p;
    if (key == "mu_max") {
        p.set_parameter(v1::PARAMETER_MU_MAX);
    } else if (key == "kt") {
        p.set_parameter(v1::PARAMETER_KT);
    } else if (key == "kr") {
        p.set_parameter(v1::PARAMETER_KR);
    } else if (key == "t_durable") {
        p.set_parameter(v1::PARAMETER_T_DURABLE);
    } else if (key == "t_release") {
        p.set_parameter(v1::PARAMETER_T_RELEASE);
    } else if (key == "mode") {
        p.set_parameter(v1::PARAMETER_MODE);
        if (value == "contact")
            p.set_mode(v1::MODE_CONTACT);
        else if (value == "grasp")
            p.set_mode(v1::MODE_GRASP);
        else if (value == "coupled")
            p.set_mode(v1::MODE_COUPLED);
        else
            throw std::invalid_argument("mode: expected contact, grasp or coupled, got '" + value +
                                        "'");
        return p;
    } else if (key == "weighting") {
        p.set_parameter(v1::PARAMETER_WEIGHTING);
        if (value == "paper")
            p.set_weighting(v1::MOMENT_WEIGHTING_PAPER);
        else if (value == "inverse-square" || value == "inverse_square")
            p.set_weighting(v1::MOMENT_WEIGHTING_INVERSE_SQUARE);
        else
            throw std::invalid_argument("weighting: expected paper or inverse-square, got '" +
                                        value + "'");
        return p;
    } else {
        throw std::invalid_argument("unknown key '" + key +
                                    "' (known: mu_max, kt, kr, weighting, mode, t_durable, "
                                    "t_release)");
    }
    p.set_number(number(key, value));
    return p;
}

} // namespace handd::handctl
