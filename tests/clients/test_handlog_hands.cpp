// handlog and two hands (minor 9): a two-hand recording's JSON carries every hand and its CSV
// hand 1's columns after hand 0's; a one-hand recording's CSV is, byte for byte, what handlog
// wrote before two hands (tests/data/roll-sphere.csv, by handlog at ef6a2af).
#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "recording/session/session_recording.hpp"

using namespace handd;

namespace {

struct Output {
    int status = -1;
    std::string out;
};

Output runHandlog(const std::string& args) {
    Output r;
    FILE* p = popen((std::string(HANDLOG_BIN) + " " + args + " 2>/dev/null").c_str(), "r");
    if (p == nullptr)
        return r;
    char buf[65536];
    for (std::size_t n = 0; (n = std::fread(buf, 1, sizeof(buf), p)) > 0;)
        r.out.append(buf, n);
    const int s = pclose(p);
    r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
    return r;
}

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<std::string> split(const std::string& line, char sep = ',') {
    std::vector<std::string> out;
    std::string cell;
    std::istringstream in(line);
    while (std::getline(in, cell, sep))
        out.push_back(cell);
    if (!line.empty() && line.back() == sep)
        out.emplace_back();
    return out;
}

// A Welcome of two hands: hand 0 right with 2 sensors, hand 1 left with 3; one object, id 7.
v1::Welcome twoHandWelcome() {
    v1::Welcome w;
    w.set_protocol_major(1);
    w.set_protocol_minor(9);
    for (int h = 0; h < 2; ++h) {
        auto* m = w.add_hands();
        m->set_side(h == 0 ? v1::HAND_SIDE_RIGHT : v1::HAND_SIDE_LEFT);
        for (int i = 0; i < 2 + h; ++i)
            m->add_sensors()->set_index(i);
    }
    *w.mutable_hand() = w.hands(0);
    w.mutable_scene()->add_objects()->set_id(7);
    return w;
}

v1::ServerMessage twoHandFrame(std::uint64_t seq) {
    v1::ServerMessage m;
    v1::Frame& f = *m.mutable_frame();
    f.set_seq(seq);
    for (int h = 0; h < 2; ++h) {
        auto* hand = f.add_hands();
        hand->set_side(h == 0 ? v1::HAND_SIDE_RIGHT : v1::HAND_SIDE_LEFT);
        hand->mutable_glove()->set_age_ns(100 * (h + 1));
        hand->mutable_tracker()->set_age_ns(10 * (h + 1));
        for (int i = 0; i < 2 + h; ++i) {
            auto* s = hand->add_sensors();
            s->set_index(i);
            s->set_state(h == 1 && i == 2 ? v1::SENSOR_STATE_CONTACT : v1::SENSOR_STATE_FREE);
            s->set_object_id(h == 1 && i == 2 ? 7 : -1);
            s->set_mu(0.25 * (h + 1));
        }
    }
    *f.mutable_glove() = f.hands(0).glove();
    *f.mutable_tracker() = f.hands(0).tracker();
    *f.mutable_sensors() = f.hands(0).sensors();
    auto* o = f.add_objects();
    o->set_id(7);
    o->mutable_world_from_object()->mutable_position()->set_x(0.5);
    o->set_grasp(v1::GRASP_STATE_SECURE_GRASP);
    o->set_hand(1);
    f.set_objects_scope(v1::OBJECTS_SCOPE_COMPLETE);
    return m;
}

std::string twoHandRecording() {
    const std::string path =
        ::testing::TempDir() + "handlog-hands-" + std::to_string(getpid()) + ".hdr";
    recording::SessionRecordingWriter writer(path, twoHandWelcome());
    for (std::uint64_t seq = 1; seq <= 3; ++seq)
        writer.write(twoHandFrame(seq));
    writer.close();
    return path;
}

} // namespace

TEST(HandlogHands, AOneHandCsvIsTheOneHandlogWroteBeforeTwoHands) {
    const std::string out = ::testing::TempDir() + "handlog-hands-one.csv";
    ASSERT_EQ(runHandlog("convert " HANDD_TEST_DATA "/roll-sphere.hdr --csv " + out).status, 0);
    const std::string was = slurp(HANDD_TEST_DATA "/roll-sphere.csv");
    ASSERT_GT(was.size(), 1000u);
    EXPECT_EQ(slurp(out), was);
}

TEST(HandlogHands, AOneHandJsonLineHasNoHands) {
    const auto r = runHandlog("play " HANDD_TEST_DATA "/roll-sphere.hdr");
    ASSERT_EQ(r.status, 0);
    std::istringstream in(r.out);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        const auto j = nlohmann::json::parse(line);
        EXPECT_EQ(j["hands"], nlohmann::json::array()) << "no hands: the one hand is the top level";
        ASSERT_EQ(j["sensors"].size(), 15u);
        for (const auto& o : j["objects"])
            EXPECT_EQ(o["hand"], 0);
        ++n;
    }
    EXPECT_GE(n, 30);
}

TEST(HandlogHands, ATwoHandCsvHasHandOnesColumnsAfterHandZeros) {
    const std::string rec = twoHandRecording();
    const std::string out = rec + ".csv";
    ASSERT_EQ(runHandlog("convert " + rec + " --csv " + out).status, 0);
    std::istringstream in(slurp(out));
    std::string header, row;
    ASSERT_TRUE(std::getline(in, header));
    const std::string s = "_state,", t = "_transition,", o = "_object,", m = "_mu,";
    auto sensor = [&](const std::string& p, int i) {
        const std::string n = p + "s" + std::to_string(i);
        return n + s + n + t + n + o + n + m + n + "_penetration";
    };
    EXPECT_EQ(header, "seq,tick,time_s,tick_monotonic_ns,glove_age_ns,tracker_age_ns," +
                          sensor("", 0) + "," + sensor("", 1) +
                          ",h1_glove_age_ns,h1_tracker_age_ns," + sensor("h1_", 0) + "," +
                          sensor("h1_", 1) + "," + sensor("h1_", 2) +
                          ",o7_x,o7_y,o7_z,o7_qw,o7_qx,o7_qy,o7_qz,o7_grasp,o7_hand,objects_scope");
    ASSERT_TRUE(std::getline(in, row));
    const auto cells = split(row);
    const auto names = split(header);
    ASSERT_EQ(cells.size(), names.size()) << row;
    auto cell = [&](const std::string& name) {
        for (std::size_t i = 0; i < names.size(); ++i)
            if (names[i] == name)
                return cells[i];
        return std::string("(no column)");
    };
    EXPECT_EQ(cell("glove_age_ns"), "100");
    EXPECT_EQ(cell("h1_glove_age_ns"), "200");
    EXPECT_EQ(cell("h1_tracker_age_ns"), "20");
    EXPECT_EQ(cell("h1_s2_state"), "CONTACT");
    EXPECT_EQ(cell("h1_s2_object"), "7");
    EXPECT_EQ(cell("h1_s0_mu"), "0.5");
    EXPECT_EQ(cell("s1_mu"), "0.25");
    EXPECT_EQ(cell("o7_grasp"), "SECURE_GRASP");
    EXPECT_EQ(cell("o7_hand"), "1");
    EXPECT_EQ(cell("objects_scope"), "complete");
}

TEST(HandlogHands, ATwoHandJsonLineCarriesEveryHand) {
    const auto r = runHandlog("play " + twoHandRecording());
    ASSERT_EQ(r.status, 0);
    std::istringstream in(r.out);
    std::string line;
    ASSERT_TRUE(std::getline(in, line));
    const auto j = nlohmann::json::parse(line);
    ASSERT_EQ(j["hands"].size(), 2u);
    EXPECT_EQ(j["hands"][1]["side"], "HAND_SIDE_LEFT");
    EXPECT_EQ(j["hands"][1]["glove"]["ageNs"], "200");
    ASSERT_EQ(j["hands"][1]["sensors"].size(), 3u);
    EXPECT_EQ(j["hands"][1]["sensors"][2]["state"], "SENSOR_STATE_CONTACT");
    EXPECT_EQ(j["hands"][0]["sensors"], j["sensors"]) << "hand 0 also at the top level";
    EXPECT_EQ(j["objects"][0]["hand"], 1);
}
