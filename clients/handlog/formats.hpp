// How handlog prints frames: canonical protobuf JSON lines, or a CSV table.
#pragma once

#include <cstddef>
#include <ostream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "handd/v1/handd.pb.h"

namespace handd::handlog {

// One line, no newline: protobuf's canonical JSON, default values included so every
// frame has the same keys (Frames by the fast emitter, see json/frame_json.hpp).
std::string jsonLine(const google::protobuf::Message& message);

// CSV columns follow the Welcome: its sensor count and its scene's object ids, then
// `objects_scope`. A Welcome of two hands (minor 9) adds hand 1's columns after hand 0's
// sensors (`h1_glove_age_ns`, `h1_tracker_age_ns`, then `h1_sI_*` per sensor of hand 1) and an
// `oID_hand` cell after each object's `oID_grasp`; a one-hand Welcome's table is minor 8's. A row
// has the cells of the objects its frame carries: every object of the scene when the scope is
// `complete` (empty cells: an object the frame's scene lacks), only those that changed since the
// row before when it is `changed` (empty cells: unchanged). A row costs what its frame carries,
// plus a comma per empty cell.
class CsvTable {
public:
    explicit CsvTable(const v1::Welcome& welcome);
    void header(std::ostream& out) const;
    void row(const v1::Frame& frame, std::ostream& out);

private:
    std::vector<int> sensors_; // per hand: the Welcome's sensor count
    std::size_t object_cells_ = 8;
    std::vector<int> object_ids_;
    std::unordered_map<int, std::size_t> column_of_; // object id -> its place in object_ids_
    std::vector<std::pair<std::size_t, const v1::ObjectFrame*>> carried_; // one row's, scratch
};

} // namespace handd::handlog
