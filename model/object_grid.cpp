// The objects' spatial hash: cells of kCell, chained in a table of twice as many buckets as
// objects.
#include "model/object_grid.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace handd::model {

namespace {

// Cells within ±1e7 fit an int32 with room; an object beyond is on the list (objects start
// within 100 m, so only a runaway motion gets there).
constexpr double kFar = 1e6; // m

} // namespace

void ObjectGrid::build(std::span<const Object> objects, std::span<const double> bounds) {
    const std::size_t n = objects.size();
    bounds_.assign(bounds.begin(), bounds.end());
    head_.assign(std::max<std::size_t>(64, std::bit_ceil(2 * n)), kNone);
    next_.assign(n, kNone);
    prev_.assign(n, kNone);
    cell_.assign(n, Cell{0, 0, 0});
    listed_.assign(n, 0);
    always_.assign(n, kNone);
    always_at_.assign(n, kNone);
    always_count_ = 0;
    largest_bound_ = 0.0;
    lo_ = Cell{0, 0, 0};
    hi_ = Cell{-1, -1, -1};
    bool any = false;
    for (std::size_t o = 0; o < n; ++o) {
        if (bounds_[o] <= kCell) {
            largest_bound_ = std::max(largest_bound_, bounds_[o]);
        }
        if (!place(static_cast<int>(o), objects[o].world_from_object.position)) {
            listed_[o] = 1;
            always_at_[o] = always_count_;
            always_[static_cast<std::size_t>(always_count_++)] = static_cast<int>(o);
            continue;
        }
        const Cell& c = cell_[o];
        for (int a = 0; a < 3; ++a) {
            lo_[a] = any ? std::min(lo_[a], c[a]) : c[a];
            hi_[a] = any ? std::max(hi_[a], c[a]) : c[a];
        }
        any = true;
        link(static_cast<int>(o));
    }
}

void ObjectGrid::update(int o, const Vec3& position) {
    const auto i = static_cast<std::size_t>(o);
    const Cell before = cell_[i];
    const bool was_listed = listed_[i] != 0;
    const bool in_cell = place(o, position);
    if (!was_listed && in_cell && cell_[i] == before) {
        return; // the common case: moved within its cell
    }
    if (was_listed) {
        // Swap the list's last entry into o's place.
        const int last = always_[static_cast<std::size_t>(--always_count_)];
        always_[static_cast<std::size_t>(always_at_[i])] = last;
        always_at_[static_cast<std::size_t>(last)] = always_at_[i];
        always_at_[i] = kNone;
        listed_[i] = 0;
    } else {
        const Cell now = cell_[i];
        cell_[i] = before; // unlink from the chain it is in
        unlink(o);
        cell_[i] = now;
    }
    if (!in_cell) {
        listed_[i] = 1;
        always_at_[i] = always_count_;
        always_[static_cast<std::size_t>(always_count_++)] = o;
        return;
    }
    for (int a = 0; a < 3; ++a) {
        lo_[a] = std::min(lo_[a], cell_[i][a]);
        hi_[a] = std::max(hi_[a], cell_[i][a]);
    }
    link(o);
}

std::size_t ObjectGrid::bucket(const Cell& c) const {
    // Three large odd multipliers (Teschner et al.'s spatial hash), in unsigned arithmetic.
    const std::uint32_t h = static_cast<std::uint32_t>(c[0]) * 73856093u ^
                            static_cast<std::uint32_t>(c[1]) * 19349663u ^
                            static_cast<std::uint32_t>(c[2]) * 83492791u;
    return static_cast<std::size_t>(h) & (head_.size() - 1);
}

bool ObjectGrid::cellRange(double a, double b, std::int32_t min, std::int32_t max, std::int32_t& lo,
                           std::int32_t& hi) {
    const double first = std::floor(a / kCell);
    const double last = std::floor(b / kCell);
    if (!(first <= static_cast<double>(max)) || !(last >= static_cast<double>(min))) {
        return false;
    }
    lo = first < static_cast<double>(min) ? min : static_cast<std::int32_t>(first);
    hi = last > static_cast<double>(max) ? max : static_cast<std::int32_t>(last);
    return true;
}

bool ObjectGrid::place(int o, const Vec3& position) {
    const auto i = static_cast<std::size_t>(o);
    if (!(bounds_[i] <= kCell)) {
        return false;
    }
    Cell c{};
    for (int a = 0; a < 3; ++a) {
        if (!(std::abs(position[a]) <= kFar)) {
            return false;
        }
        c[a] = static_cast<std::int32_t>(std::floor(position[a] / kCell));
    }
    cell_[i] = c;
    return true;
}

void ObjectGrid::link(int o) {
    const auto i = static_cast<std::size_t>(o);
    int& head = head_[bucket(cell_[i])];
    prev_[i] = kNone;
    next_[i] = head;
    if (head >= 0) {
        prev_[static_cast<std::size_t>(head)] = o;
    }
    head = o;
}

void ObjectGrid::unlink(int o) {
    const auto i = static_cast<std::size_t>(o);
    if (prev_[i] >= 0) {
        next_[static_cast<std::size_t>(prev_[i])] = next_[i];
    } else {
        head_[bucket(cell_[i])] = next_[i];
    }
    if (next_[i] >= 0) {
        prev_[static_cast<std::size_t>(next_[i])] = prev_[i];
    }
    next_[i] = kNone;
    prev_[i] = kNone;
}

} // namespace handd::model
